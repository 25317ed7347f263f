"""Topology identity: every checkpoint and artifact records the template digest; mismatches are errors."""
from __future__ import annotations

from animallift.errors import TopologyMismatchError


def check_digest(recorded: str | None, template=None, what: str = "artifact") -> None:
    """Raise TopologyMismatchError unless ``recorded`` equals the (default) template's digest."""
    if template is None:
        from animallift.canon.template import load_template
        template = load_template()
    if recorded != template.digest:
        raise TopologyMismatchError(
            f"{what} was made for canonical template {recorded or '<none recorded>'}, but this installation's "
            f"template is {template.digest}; regenerate the {what} with this version (or install the version "
            f"that made it)")
