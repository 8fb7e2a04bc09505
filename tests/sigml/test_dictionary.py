"""The NGT dictionary: every vendored SiGML sign imported, checked, and the shipped QSL
lexicon exactly what `import` makes of it (a golden file per sign)."""

from __future__ import annotations

import json
import subprocess
import sys
from pathlib import Path

import pytest

from reactive_gest.dictionaries import dictionary_folder
from reactive_gest.qsl.loading import load_files

ROOT = Path(__file__).resolve().parents[2]
SIGML = ROOT / "data" / "ngt-sigml"
SHIPPED = dictionary_folder("ngt")


@pytest.fixture(scope="module")
def imported(tmp_path_factory: pytest.TempPathFactory) -> tuple[Path, dict[str, object], str]:
    out = tmp_path_factory.mktemp("ngt")
    report = out / "report.json"
    proc = subprocess.run(
        [
            sys.executable,
            "-m",
            "reactive_gest",
            "import",
            str(SIGML),
            "-o",
            str(out / "qsl"),
            "--report",
            str(report),
            "--quiet",
        ],
        capture_output=True,
        text=True,
        timeout=300,
    )
    assert "Traceback" not in proc.stderr
    return out / "qsl", json.loads(report.read_text()), proc.stdout + proc.stderr


def test_every_sign_is_read_and_the_counts_add_up(imported: tuple[Path, dict, str]) -> None:
    _, report, _ = imported
    assert report["read"] == report["exact"] + report["approximated"] + report["refused"]
    assert report["imported"] == report["exact"] + report["approximated"]
    assert report["read"] == 1468 == len(report["signs"])
    assert report["imported"] >= 0.97 * report["read"]
    statuses = {s["status"] for s in report["signs"]}
    assert statuses <= {"exact", "approximated", "refused"}
    approximated = [s for s in report["signs"] if s["status"] == "approximated"]
    assert all(s["warnings"] for s in approximated)
    assert report["features"]["handconfig.second_handshape"] > 0


def test_repeated_glosses_get_a_suffix_and_the_whole_output_is_one_lexicon(
    imported: tuple[Path, dict, str],
) -> None:
    out, report, _ = imported
    ids = [s["id"] for s in report["signs"]]
    assert len(ids) == len(set(ids))
    assert any(i.endswith("-2") for i in ids)
    loaded = load_files([], [out])
    assert not loaded.errors, [loaded.render(d) for d in loaded.errors[:3]]
    assert len(loaded.documents) == len(ids)


def test_the_shipped_dictionary_is_what_import_makes(imported: tuple[Path, dict, str]) -> None:
    out, _, _ = imported
    assert SHIPPED is not None
    made = {p.name: p.read_text() for p in out.glob("*.qsl")}
    shipped = {p.name: p.read_text() for p in SHIPPED.glob("*.qsl")}
    assert made.keys() == shipped.keys()
    differ = [name for name in made if made[name] != shipped[name]]
    assert not differ, f"{len(differ)} differ, e.g. {differ[:3]}: run scripts/build_dictionary.sh"
    assert (SHIPPED / "LICENSE").is_file() and (SHIPPED / "NOTICE.md").is_file()


def test_the_imported_files_are_in_canonical_form(imported: tuple[Path, dict, str]) -> None:
    out, _, _ = imported
    files = sorted(out.glob("*.qsl"))[:400]
    proc = subprocess.run(
        [sys.executable, "-m", "reactive_gest", "fmt", "--check", *map(str, files)],
        capture_output=True,
        text=True,
        timeout=120,
    )
    assert proc.returncode == 0, proc.stdout[:500]


def test_a_phrase_of_glosses_compiles_against_the_shipped_dictionary(tmp_path: Path) -> None:
    phrase = tmp_path / "p.qsl"
    phrase.write_text("begin phrase Greeting\n  AANKLEDEN\n  EEN_1\nend phrase\n")
    proc = subprocess.run(
        [sys.executable, "-m", "reactive_gest", "estimate", "--lexicon", "ngt", str(phrase)],
        capture_output=True,
        text=True,
        timeout=120,
    )
    assert proc.returncode == 0, proc.stderr
    assert "AANKLEDEN" in proc.stdout and "EEN_1" in proc.stdout
