"""The `ppal` subcommands that live in the diagrams layer."""
