"""CLI verbs. Each module here defines ``register(subparsers)`` which adds one flat verb whose handler
is stored as ``func`` (``args.func(args) -> int``). The CLI discovers the modules; no central list to edit."""
