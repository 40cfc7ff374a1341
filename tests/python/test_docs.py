"""The repository's documents: every docs/*.md#anchor that the code, the tests and the documents
cite is a heading of that document, and no document outside the repository is cited."""
import pathlib
import re

ROOT = pathlib.Path(__file__).resolve().parents[2]


def slug(heading):
    """A heading's anchor as GitHub makes it: lower case, punctuation dropped, spaces to hyphens."""
    return re.sub(r"[^\w\- ]", "", heading.strip().lower()).replace(" ", "-")


def anchors(document):
    text = (ROOT / "docs" / document).read_text()
    return {slug(m.group(1)) for m in re.finditer(r"^#+ (.+)$", text, re.M)}


SOURCE_FOLDERS = ("native", "tests", "bench", "scripts", "addon", "docs", "blend_samples")


def tracked_text_files():
    """The repository's sources and documents (not its build folders, which may hold copies)."""
    yield ROOT / "README.md"
    for folder in SOURCE_FOLDERS:
        for path in sorted((ROOT / folder).rglob("*")):
            if path.suffix in {".cpp", ".h", ".py", ".md", ".sh", ".txt", ".toml"} and path.is_file():
                yield path


def test_every_cited_anchor_exists():
    known = {doc: anchors(doc) for doc in ("DESIGN.md", "EXPERIMENTS.md")}
    cited = 0
    for path in tracked_text_files():
        for doc, anchor in re.findall(r"(DESIGN\.md|EXPERIMENTS\.md)#([\w\-]+)", path.read_text()):
            cited += 1
            assert anchor in known[doc], f"{path.relative_to(ROOT)} cites {doc}#{anchor}, not a heading there"
    assert cited > 40  # the code cites the design record throughout


def test_no_document_outside_the_repository_is_cited():
    for path in tracked_text_files():
        if path.name == "test_docs.py":
            continue
        text = path.read_text()
        for name in ("ALGORITHM" + ".md", "STYLE" + ".md"):
            assert name not in text, f"{path.relative_to(ROOT)} cites {name}, which is not in the repository"
