"""Builds the documentation site into target/docs/ (Sphinx, from the repository's Markdown):
the README as the home page, a guide per audience, the interface and the models, the Python
API reference from the package's docstrings, the CLI reference from the command's parser, and
the architecture, performance, platforms and tests pages. The sources are assembled into
target/docs-src first, with the repository's links (README <-> docs/) made the site's.

    .venv/bin/python python/docs_site.py
"""

import argparse
import re
import shutil
import subprocess
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
SOURCE = ROOT / "target" / "docs-src"
SITE = ROOT / "target" / "docs"

PAGES = ["interface", "models", "python", "detection-log", "platforms", "performance", "tests"]
GUIDES = ["fmi-tools", "python-users", "datasets"]
# What the API page documents, in order: (heading, [(directive, name)]).
API = [
    ("Simulate", [("autofunction", "simulate"), ("autodata", "MODELS")]),
    ("Fit", [("autofunction", "fit_valve"), ("autoclass", "ValveFit"),
             ("autofunction", "compare_models"), ("autofunction", "fit_loop"),
             ("autoclass", "LoopFit")]),
    ("Detect", [("autofunction", "detect"), ("autoclass", "Detection")]),
    ("The FMUs", [("autofunction", "fmu_path")]),
    ("Datasets", [("automodule", "dataset.distribution"), ("automodule", "dataset.plant")]),
]


def site_links(text):
    """The repository's links as the site has them: docs/X.md is X.md, the README the index."""
    text = text.replace("](../README.md)", "](index.md)")
    text = re.sub(r"\]\(docs/", "](", text)
    return text.replace("](ARCHITECTURE.md)", "](architecture.md)")


def toctree():
    entries = [f"guides/{g}" for g in GUIDES] + PAGES + ["api", "cli", "architecture"]
    return "\n\n```{toctree}\n:hidden:\n:maxdepth: 1\n\n" + "\n".join(entries) + "\n```\n"


def api_page():
    lines = ["# Python API", "", "[Back to the README](index.md)", "",
             "Generated from the docstrings of the installed `stictionvalve` package.", ""]
    for heading, items in API:
        lines += [f"## {heading}", "", "```{eval-rst}"]
        for directive, name in items:
            options = "\n   :members:" if directive in ("autoclass", "automodule") else ""
            lines.append(f".. {directive}:: stictionvalve.{name}{options}\n")
        lines += ["```", ""]
    return "\n".join(lines)


def cli_page():
    from stictionvalve import cli

    parser, _ = cli.parser()
    lines = ["# Command line", "", "[Back to the README](index.md)", "",
             "Generated from the `stictionvalve` command's own parser.", "",
             "```text", parser.format_help().rstrip(), "```", ""]
    subparsers = next(a for a in parser._actions if isinstance(a, argparse._SubParsersAction))
    for name, sub in subparsers.choices.items():
        lines += [f"## stictionvalve {name}", "", "```text", sub.format_help().rstrip(), "```",
                  ""]
    return "\n".join(lines)


def assemble():
    shutil.rmtree(SOURCE, ignore_errors=True)
    (SOURCE / "guides").mkdir(parents=True)
    shutil.copy(ROOT / "docs" / "site" / "conf.py", SOURCE / "conf.py")
    readme = site_links((ROOT / "README.md").read_text())
    (SOURCE / "index.md").write_text(readme + toctree())
    (SOURCE / "architecture.md").write_text(
        "[Back to the README](index.md)\n\n" + (ROOT / "ARCHITECTURE.md").read_text())
    for page in PAGES:
        (SOURCE / f"{page}.md").write_text(site_links((ROOT / "docs" / f"{page}.md").read_text()))
    for guide in GUIDES:
        text = (ROOT / "docs" / "guides" / f"{guide}.md").read_text()
        (SOURCE / "guides" / f"{guide}.md").write_text(text)
    for image in (ROOT / "docs").glob("*.png"):
        shutil.copy(image, SOURCE / image.name)
    (SOURCE / "api.md").write_text(api_page())
    (SOURCE / "cli.md").write_text(cli_page())


def main():
    assemble()
    shutil.rmtree(SITE, ignore_errors=True)
    # -W: a warning (a link to a page that is not there, a docstring that does not parse) fails.
    subprocess.run([sys.executable, "-m", "sphinx", "-q", "-W", "--keep-going", "-b", "html",
                    str(SOURCE), str(SITE)], check=True)
    print(f"wrote {SITE / 'index.html'}")


if __name__ == "__main__":
    main()
