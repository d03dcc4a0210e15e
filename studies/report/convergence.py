"""The files of ``carbody convergence``: the JSON result, its Markdown table and its figure."""

from pathlib import Path

from ..analyses.convergence import format_convergence
from ..files import write_json_atomic, write_text_atomic
from .plots import convergence_figure

__all__ = ["write_convergence"]


def write_convergence(result, path):
    """Write ``path`` (JSON), the Markdown table beside it (.md) and the plot (.png)."""
    path = Path(path)
    markdown, png = path.with_suffix(".md"), path.with_suffix(".png")
    write_json_atomic(path, result.to_json())
    write_text_atomic(markdown, format_convergence(result) + "\n")
    convergence_figure(result, png)
    return path, markdown, png
