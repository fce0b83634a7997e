from gazesim.cli import main

main()
