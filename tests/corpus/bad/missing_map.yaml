start: {x: 3, y: 3, psi: 0}
goal: {x: 14, y: 4.5, psi: 0}
