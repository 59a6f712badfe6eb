# a scenario will go here
