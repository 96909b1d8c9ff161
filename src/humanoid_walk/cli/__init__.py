"""The command line: argument parsing and the sub-commands, each a thin layer over the stages.

May import everything.
"""
