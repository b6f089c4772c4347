from biped_cli.cli.main import main

main()
