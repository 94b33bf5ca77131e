"""``python -m symplan`` is the ``symplan`` command."""

from .cli import main

raise SystemExit(main())
