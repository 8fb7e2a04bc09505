"""The web viewer in a real browser (headless Chromium through Selenium) against the real
`serve --web` process: the signer moves when a sign is performed from the page, the
caption follows, a QSL typo is shown at its place, dropped files play, and the page's
console stays clean."""

from __future__ import annotations

import base64
import io
import subprocess
import time
from collections.abc import Iterator
from pathlib import Path
from typing import Any

import numpy as np
import pytest
from browser import chromium
from live_helpers import THANKS, command, served
from PIL import Image
from selenium.webdriver.common.by import By
from selenium.webdriver.support.ui import Select

SIGN = """begin seq-gestem Hello_there right-arm
  pointing(point(right-forward-up, distal))
  pointing(point(left-forward-up, medial))
end seq-gestem
"""
TYPO = "begin seq-gestem Bad right-arm\n  pointin(point(forward, distal))\nend seq-gestem\n"


def wait_for(driver: Any, script: str, timeout: float = 30.0) -> Any:
    """The value of ``script`` once it is truthy."""
    deadline = time.monotonic() + timeout
    while time.monotonic() < deadline:
        value = driver.execute_script(script)
        if value:
            return value
        time.sleep(0.05)
    raise AssertionError(f"never true: {script}; console: {driver.get_log('browser')}")


def canvas(driver: Any) -> np.ndarray:  # type: ignore[type-arg]
    """What the signer's canvas shows now (the drawing alone, no caption over it)."""
    url = driver.execute_script("return window.reactiveGest.snapshot()")
    png = base64.b64decode(url.split(",", 1)[1])
    return np.asarray(Image.open(io.BytesIO(png)).convert("RGB")).astype(np.int16)


def changed(a: np.ndarray, b: np.ndarray) -> float:  # type: ignore[type-arg]
    """The share of pixels that differ visibly between two screenshots."""
    return float((np.abs(a - b).max(axis=2) > 40).mean())


def console_errors(driver: Any) -> list[dict[str, Any]]:
    return [e for e in driver.get_log("browser") if e["level"] == "SEVERE"]


@pytest.fixture
def page(tmp_path: Path) -> Iterator[Any]:
    with served(tmp_path, "--web", "127.0.0.1:0") as (proc, _, _):
        url = proc.expect("web ").split()[1]
        driver = chromium()
        try:
            driver.get(url)
            wait_for(driver, "return window.reactiveGest && window.reactiveGest.ready")
            wait_for(driver, "return window.reactiveGest.received > 20")
            yield driver
        finally:
            driver.quit()


def perform(driver: Any, text: str, kind: str = "qsl") -> None:
    box = driver.find_element(By.ID, "source")
    driver.execute_script("arguments[0].value = arguments[1]", box, text)
    Select(driver.find_element(By.ID, "kind")).select_by_value(kind)
    driver.find_element(By.ID, "perform").click()


def test_a_sign_performed_from_the_page_moves_the_signer_and_its_caption(page: Any) -> None:
    time.sleep(0.3)
    at_rest = canvas(page)
    assert changed(at_rest, canvas(page)) < 0.001  # at rest, nothing moves
    perform(page, SIGN)
    wait_for(page, "return window.reactiveGest.caption === 'Hello_there'")
    time.sleep(0.8)
    moving = canvas(page)
    assert changed(at_rest, moving) > 0.005
    assert page.find_element(By.ID, "caption").text == "Hello_there"
    assert page.find_element(By.ID, "errors").text == ""
    perform(page, "You", kind="id")  # a description of the loaded lexicon, by its id
    wait_for(page, "return window.reactiveGest.caption.endsWith('You')")
    page.find_element(By.ID, "interrupt").click()
    replies = wait_for(page, "const r = window.reactiveGest.replies; return r.length >= 3 && r")
    assert [r["type"] for r in replies[:3]] == ["accepted", "accepted", "accepted"]
    assert console_errors(page) == []


def test_a_qsl_typo_is_shown_at_its_place(page: Any) -> None:
    perform(page, TYPO)
    text = wait_for(page, "return document.getElementById('errors').textContent")
    assert text.startswith("2:3: error: unknown primitive 'pointin'")
    cursor = page.execute_script("return document.getElementById('source').selectionStart")
    assert cursor == TYPO.index("pointin")
    assert console_errors(page) == []


@pytest.fixture(scope="module")
def thanks_files(tmp_path_factory: pytest.TempPathFactory) -> dict[str, Path]:
    out = tmp_path_factory.mktemp("dropped")
    motion, glb = out / "thanks.npz", out / "thanks.glb"
    subprocess.run(command("simulate", str(THANKS), "-o", str(motion)), check=True,
                   capture_output=True, timeout=120)  # fmt: skip
    subprocess.run(command("export", str(motion), "-o", str(glb)), check=True,
                   capture_output=True, timeout=120)  # fmt: skip
    return {".glb": glb, ".npz": motion}


DROP = """
const [name, data] = arguments;
const bytes = Uint8Array.from(atob(data), (c) => c.charCodeAt(0));
const files = new DataTransfer();
files.items.add(new File([bytes], name));
document.dispatchEvent(new DragEvent("drop", { dataTransfer: files, bubbles: true }));
"""


@pytest.mark.parametrize("suffix", [".glb", ".npz"])
def test_a_dropped_file_plays_on_the_page(
    page: Any, thanks_files: dict[str, Path], suffix: str
) -> None:
    path = thanks_files[suffix]
    before = canvas(page)
    page.execute_script(DROP, path.name, base64.b64encode(path.read_bytes()).decode())
    wait_for(page, f"return window.reactiveGest.playing === '{path.name}'")
    captions = set()
    shots = []
    for _ in range(8):
        time.sleep(0.5)
        shots.append(canvas(page))
        captions.add(page.execute_script("return window.reactiveGest.caption"))
    assert max(changed(before, s) for s in shots) > 0.005  # the file's signer moves
    assert "Thank you" in " ".join(captions)  # its captions, from the file's markers
    assert console_errors(page) == []
