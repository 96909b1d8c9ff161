"""Sub-commands of `humanoid-walk`; each module has `add_arguments(parser)` and `main(args)`."""
