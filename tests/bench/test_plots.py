"""The Pareto pictures read: every configuration named, no label over another or over a
point, none outside its panel (the labels stood over each other: ``paper`` over
``paper-closed``, ``cheap`` over ``accurate``)."""

import json
from pathlib import Path

import pytest

import tangent_unit.bench.plots as plots

BENCH = Path(__file__).resolve().parents[2] / "docs" / "bench.json"


@pytest.fixture(scope="module")
def figure():
    """The committed benchmark's picture, as drawn (its figure, not the PNG)."""
    kept = {}
    real = plots._save

    def keep(fig, path, plt):
        kept["fig"] = fig
    plots._save = keep
    try:
        result = json.loads(BENCH.read_text(encoding="utf-8"))
        plots.plot_pareto(result, "unused.png")
    finally:
        plots._save = real
    return kept["fig"], result


def _boxes(fig, ax):
    from matplotlib.text import Text
    renderer = fig.canvas.get_renderer()
    out = []
    for text in ax.texts:
        if hasattr(text, "update_positions"):
            text.update_positions(renderer)
        out.append((text.get_text(), Text.get_window_extent(text, renderer)))
    return out


def test_no_label_stands_over_another_or_outside_its_panel(figure):
    fig, _ = figure
    fig.canvas.draw()
    renderer = fig.canvas.get_renderer()
    for ax in fig.axes:
        frame = ax.get_window_extent(renderer)
        boxes = _boxes(fig, ax)
        for k, (a, box) in enumerate(boxes):
            assert plots._overlap(box, frame) >= box.width * box.height - 1, a
            for b, other in boxes[k + 1:]:
                assert plots._overlap(box, other) == 0, (a, b)


def test_every_configuration_that_fits_is_named(figure):
    fig, result = figure
    fig.canvas.draw()
    for k, ax in enumerate(fig.axes):
        target = result["targets"][k // len(plots._AXES)]
        key = plots._AXES[k % len(plots._AXES)][0]
        named = {name.strip() for text, _ in _boxes(fig, ax)
                 for name in text.replace("\n", " ").split(",")}
        want = {e["name"] for e in result["configs"]
                if e["fits"][target] and e[key][target] is not None}
        assert want <= named, want - named


def test_a_planted_overlap_is_seen():
    from matplotlib.transforms import Bbox
    assert plots._overlap(Bbox.from_bounds(0, 0, 10, 10), Bbox.from_bounds(5, 5, 10, 10)) == 25
    assert plots._overlap(Bbox.from_bounds(0, 0, 10, 10), Bbox.from_bounds(10, 0, 5, 5)) == 0
