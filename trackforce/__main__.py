"""``python -m trackforce``: the ``trackforce`` command (``trackforce.cli``)."""

from .cli import main

if __name__ == "__main__":   # not when multiprocessing's spawn imports it (fit --pool processes)
    raise SystemExit(main())
