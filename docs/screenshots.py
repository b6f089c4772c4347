"""Regenerate docs/screenshots/: one page of the report and one printed workbook page.

Builds a small grid report (2 seeds at 25 and 200 strides, 2 seeds of the forgetting study) in
a temporary folder, then
* prints the Final workbook of the hip's 25-stride learning run to PDF with LibreOffice
  (``libreoffice --headless --convert-to pdf``) and rasterises its first page (``pdftoppm``);
* captures, with headless Chromium, the report's HTML cut to its figures' heading and the hip's
  time figure (Fig. 9.16) with its caption: the report's own markup and style sheet, without the
  tables above it (headless Chromium does not scroll to a fragment before its screenshot).

Needs ``libreoffice``, ``pdftoppm`` (poppler-utils) and ``chromium`` on the PATH; run it as
``make screenshots`` or ``python docs/screenshots.py [OUT_DIR]``.
"""

from __future__ import annotations

import shutil
import subprocess
import sys
import tempfile
from pathlib import Path

from matplotlib.image import imread, imsave

from biped_cli.config import resolve
from biped_cli.experiments.parallel import execute_plan
from biped_cli.experiments.sweep import SweepOptions, plan
from biped_cli.report.build import REPORT_HTML, build_report

TOOLS = ("libreoffice", "pdftoppm", "chromium")
FIGURE = "fig_9_16_hip_learning_time"  # the report page to show: a time figure and its caption
WORKBOOK = "Final_HIP_learning_25.xlsx"


def _run(*args: str) -> None:
    subprocess.run(args, check=True, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)


def build(tmp: Path) -> tuple[Path, Path]:
    """A small grid report and its first seed's workbooks under ``tmp``; (report, workbook)."""
    results = tmp / "results"
    config = resolve(None, {"run": {"backend": "grid"}})
    opts = SweepOptions(
        results=results, seeds=2, forgetting_seeds=2, strides=(25, 200), workbooks="first", jobs=1
    )
    execute_plan(plan(config, opts), jobs=1)
    outcome = build_report(results, results / "report", config)
    workbook = next(results.rglob(WORKBOOK))
    return outcome.out / REPORT_HTML, workbook


def workbook_page(workbook: Path, tmp: Path, out: Path) -> Path:
    """The workbook's first printed page as PNG (LibreOffice's PDF, page 1, 80 dpi)."""
    _run("libreoffice", "--headless", "--convert-to", "pdf", "--outdir", str(tmp), str(workbook))
    pdf = tmp / workbook.with_suffix(".pdf").name
    stem = tmp / "workbook"
    _run("pdftoppm", "-png", "-r", "80", "-f", "1", "-l", "1", "-singlefile", str(pdf), str(stem))
    return _shrink(stem.with_suffix(".png"), out / "workbook_page.png")


def report_page(html: Path, out: Path) -> Path:
    """The report's page at ``FIGURE`` (its heading, the figure, its caption), via Chromium."""
    text = html.read_text()
    head = text[: text.index("<body>") + len("<body>")]
    heading = text[text.index("<h2>Figures") :].split("\n", 1)[0]
    start = text.index(f'<figure id="{FIGURE}"')
    figure = text[start : text.index("</figure>", start) + len("</figure>")]
    page = html.with_name("page.html")
    page.write_text(f"{head}\n{heading}\n{figure}\n</body></html>\n")
    target = out / "report_page.png"
    _run(
        "chromium", "--headless", "--no-sandbox", "--disable-gpu", "--hide-scrollbars",
        f"--screenshot={target}", "--window-size=1100,640", page.as_uri(),
    )  # fmt: skip
    return _shrink(target, target)


def _shrink(src: Path, dst: Path) -> Path:
    """Rewrite ``src`` as an 8-bit RGB PNG at ``dst`` (drops alpha; keeps the files small)."""
    image = imread(src)[..., :3]
    imsave(dst, image)
    return dst


def main(out: Path) -> None:
    """Write ``report_page.png`` and ``workbook_page.png`` into ``out``."""
    missing = [t for t in TOOLS if shutil.which(t) is None]
    if missing:
        sys.exit(f"screenshots need {', '.join(missing)} on the PATH")
    out.mkdir(parents=True, exist_ok=True)
    with tempfile.TemporaryDirectory() as name:
        tmp = Path(name)
        html, workbook = build(tmp)
        for path in (workbook_page(workbook, tmp, out), report_page(html, out)):
            print(f"wrote {path} ({path.stat().st_size // 1024} KB)")


if __name__ == "__main__":
    main(Path(sys.argv[1]) if len(sys.argv) > 1 else Path(__file__).parent / "screenshots")
