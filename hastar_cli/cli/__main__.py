"""`python -m hastar_cli.cli`: the same as the `hastar` command."""

from hastar_cli.cli.app import main

main()
