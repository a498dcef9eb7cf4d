"""The README's two commands, exactly as written in its "Try it" section: the first installs
pmwatch and opens the UI on sample_logs/, the second installs the test dependencies and runs the
tests. .ci/run runs both verbatim (``python3 tests/readme_commands.py run|test`` prints one), so
the README and the product cannot drift apart."""

from __future__ import annotations

import re
import sys
from pathlib import Path

README = Path(__file__).resolve().parents[1] / "README.md"


def commands(readme: str) -> dict[str, str]:
    """``{"run": …, "test": …}``: the two ``sh`` blocks of the README's "Try it" section, in order."""
    section = re.search(r"^## Try it\n(.*?)(?=^## |\Z)", readme, re.M | re.S)
    if section is None:
        raise ValueError("the README has no '## Try it' section")
    blocks = [b.strip() for b in re.findall(r"^```sh\n(.*?)^```", section.group(1), re.M | re.S)]
    if len(blocks) != 2:
        raise ValueError(f"the README's 'Try it' section has {len(blocks)} sh blocks, not 2 (run, test)")
    return {"run": blocks[0], "test": blocks[1]}


if __name__ == "__main__":
    if len(sys.argv) != 2 or sys.argv[1] not in ("run", "test"):
        sys.exit("usage: readme_commands.py run|test")
    print(commands(README.read_text(encoding="utf-8"))[sys.argv[1]])
