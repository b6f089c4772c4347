from biped_cli.cli import main

main()
