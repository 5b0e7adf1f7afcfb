# Sphinx configuration of the documentation site (python/docs_site.py assembles the sources
# into target/docs-src and builds target/docs). Sphinx, because the Python API reference comes
# from the package's own docstrings (autodoc) and the pages stay Markdown (MyST).
project = "StictionValve"
author = "The StictionValve developers"
copyright = "2026, The StictionValve developers"
extensions = ["myst_parser", "sphinx.ext.autodoc"]
source_suffix = {".md": "markdown"}
myst_heading_anchors = 3
html_theme = "alabaster"
html_theme_options = {"description": "A sticky control valve as an FMU, from Rust",
                      "fixed_sidebar": True}
html_sidebars = {"**": ["about.html", "navigation.html", "searchbox.html"]}
autodoc_member_order = "bysource"
html_show_sourcelink = False


def setup(app):
    # The package's docstrings are plain text, not reStructuredText: a bar (|x|, an absolute
    # value) would read as a substitution.
    def plain_text(app, what, name, obj, options, lines):
        lines[:] = [line.replace("|", "\\|") for line in lines]

    app.connect("autodoc-process-docstring", plain_text)
