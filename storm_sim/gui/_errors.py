"""How a failure reads on the page: one line (the server stays up, the previous state stays)."""

from __future__ import annotations


def error_text(error: BaseException) -> str:
    """One line for the message panel: the message of a user's error (``ValueError``, ``OSError``: they name
    the file and the problem), else the exception's type and message."""
    text = " ".join(str(error).split()) or type(error).__name__
    return text if isinstance(error, (ValueError, OSError)) else f"{type(error).__name__}: {text}"
