from demobot.app import main

main()
