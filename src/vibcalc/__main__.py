from vibcalc.cli import main

main()
