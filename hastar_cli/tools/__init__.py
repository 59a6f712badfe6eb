"""Developer tools shipped with the package (the benchmark)."""
