from biped_cli.cli.app import main

main()
