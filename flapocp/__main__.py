"""Entry point for ``python -m flapocp``."""

from flapocp.cli import main

raise SystemExit(main())
