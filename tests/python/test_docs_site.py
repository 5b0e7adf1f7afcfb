"""The documentation site (python/docs_site.py, target/docs/) opened in headless Chromium, a real
browser: every page reachable from the home page, none empty, every image loaded, every link
inside the site pointing at a page (and an anchor) that exists. Links that leave the site
cannot be followed here (no network) and are only counted."""

import re
from pathlib import Path
from urllib.parse import unquote, urldefrag, urlparse

import pytest

ROOT = Path(__file__).resolve().parents[2]
SITE = ROOT / "target" / "docs"
# Sphinx's own generated pages, reached by the search box and the index, not by the text.
GENERATED = {"genindex.html", "search.html", "py-modindex.html"}


@pytest.fixture(scope="module")
def browser():
    if not (SITE / "index.html").is_file():
        pytest.fail(f"{SITE} is missing: run `.venv/bin/python python/docs_site.py` first")
    from selenium import webdriver
    from selenium.webdriver.chrome.options import Options
    from selenium.webdriver.chrome.service import Service

    options = Options()
    options.binary_location = "/usr/bin/chromium"
    for argument in ("--headless=new", "--no-sandbox", "--disable-gpu",
                     "--disable-dev-shm-usage"):
        options.add_argument(argument)
    driver = webdriver.Chrome(service=Service("/usr/bin/chromedriver"), options=options)
    yield driver
    driver.quit()


def local(url):
    parsed = urlparse(url)
    return Path(unquote(parsed.path)) if parsed.scheme == "file" else None


@pytest.fixture(scope="module")
def crawl(browser):
    """Every page reached from index.html: its text length, broken images, and links."""
    pages, queue = {}, [SITE / "index.html"]
    while queue:
        page = queue.pop()
        if page in pages:
            continue
        browser.get(page.as_uri())
        found = browser.execute_script("""
            const body = document.querySelector('div.body') || document.body;
            return {
              text: body.innerText.trim().length,
              broken: [...document.images]
                .filter(i => !(i.complete && i.naturalWidth > 0)).map(i => i.src),
              links: [...document.querySelectorAll('a[href]')].map(a => a.href),
            };""")
        pages[page] = found
        for link in found["links"]:
            target = local(urldefrag(link)[0])
            if target and target.suffix == ".html" and target.is_file() \
                    and target.name not in GENERATED:
                queue.append(target)
    return pages


def test_every_page_is_reached_from_the_home_page(crawl):
    built = {p for p in SITE.rglob("*.html") if p.name not in GENERATED}
    assert built - set(crawl) == set(), "pages no link reaches"
    # The pages the site promises: one per audience, the interface and models, the API and
    # CLI references, architecture, performance, platforms and tests.
    names = {str(p.relative_to(SITE)) for p in crawl}
    for page in ["index.html", "guides/fmi-tools.html", "guides/python-users.html",
                 "guides/datasets.html", "interface.html", "models.html", "python.html",
                 "api.html", "cli.html", "architecture.html", "performance.html",
                 "platforms.html", "tests.html"]:
        assert page in names, page


def test_no_page_is_empty(crawl):
    for page, found in crawl.items():
        assert found["text"] > 300, f"{page.relative_to(SITE)} shows {found['text']} characters"


def test_every_image_loads(crawl):
    for page, found in crawl.items():
        assert found["broken"] == [], f"{page.relative_to(SITE)}: {found['broken']}"


def test_every_link_inside_the_site_has_its_page_and_anchor(crawl):
    outside = 0
    for page, found in crawl.items():
        for link in found["links"]:
            url, anchor = urldefrag(link)
            target = local(url)
            if target is None:
                outside += 1
                continue
            assert target.is_file(), f"{page.relative_to(SITE)} links to a missing {target}"
            if anchor and target.suffix == ".html":
                ids = set(re.findall(r'id="([^"]+)"', target.read_text()))
                assert unquote(anchor) in ids, f"{page.relative_to(SITE)}: #{anchor} in {target}"
    print(f"{outside} links leave the site (not followed: no network here)")


def test_the_references_are_generated_from_the_code(crawl):
    api = (SITE / "api.html").read_text()
    for name in ("stictionvalve.simulate", "stictionvalve.detect", "stictionvalve.fmu_path",
                 "stictionvalve.fit_valve"):
        assert f'id="{name}"' in api, name
    cli = (SITE / "cli.html").read_text()
    for option in ("--op-range", "--compression", "--loops", "--every"):
        assert option in cli, option
