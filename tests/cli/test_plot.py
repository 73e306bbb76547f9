"""`softfoam plot DIR`: PNG figures from a results folder alone; broken folders exit 2.

One tiny strip and one tiny honeycomb run per module (seconds each); every other test
works on copies of their folders, damaged on purpose.
"""

from __future__ import annotations

import json
import shutil
import struct
from pathlib import Path

import pytest

from softfoam_app.cli import main

CASES = Path(__file__).parents[1] / "cases"
PNG_SIGNATURE = b"\x89PNG\r\n\x1a\n"


@pytest.fixture(scope="module")
def strip_run(tmp_path_factory) -> Path:
    out = tmp_path_factory.mktemp("plot_strip")
    code = main(
        [
            "run",
            str(CASES / "tiny_strip.yaml"),
            "--out",
            str(out / "res"),
            "--quiet",
            "--set",
            f"mesh.cache_dir={out / 'meshes'}",
        ]
    )
    assert code == 0
    return out / "res"


@pytest.fixture
def strip_copy(strip_run, tmp_path) -> Path:
    """A copy to damage, without figures from earlier tests."""
    copy = tmp_path / "res"
    shutil.copytree(strip_run, copy, ignore=shutil.ignore_patterns("figures"))
    return copy


def png_size(path: Path) -> tuple[int, int]:
    """Width and height from the IHDR chunk; fails on anything that is not a whole PNG."""
    data = path.read_bytes()
    assert data[:8] == PNG_SIGNATURE, f"{path} is not a PNG"
    assert data[12:16] == b"IHDR" and data.endswith(b"IEND\xaeB`\x82"), f"{path} is truncated"
    return struct.unpack(">II", data[16:24])


def assert_sensible_png(path: Path) -> None:
    width, height = png_size(path)
    assert 400 <= width <= 3000 and 300 <= height <= 3000, (path, width, height)
    assert 10_000 < path.stat().st_size < 1_000_000, path


def test_default_figures_of_a_strip(strip_run, capsys):
    assert main(["plot", str(strip_run)]) == 0
    figures = strip_run / "figures"
    names = sorted(p.name for p in figures.iterdir())
    assert "G_v.png" in names and "crack_tip.png" in names
    # Three spread snapshots of the representative level: the first steady one.
    summary = json.loads((strip_run / "summary.json").read_text())
    first_steady = next(lv["folder"] for lv in summary["levels"] if lv["status"] == "steady")
    snapshots = [n for n in names if n.startswith("fields_")]
    assert len(snapshots) == 3 and all(n.startswith(f"fields_{first_steady}_t") for n in snapshots)
    assert not [n for n in names if ".tmp" in n]  # written through a temporary, then renamed
    for name in names:
        assert_sensible_png(figures / name)
    logged = capsys.readouterr().err
    assert all(str(figures / name) in logged for name in names)


def test_times_select_snapshots_in_every_level_that_has_them(strip_run, tmp_path):
    out = tmp_path / "figs"
    assert main(["plot", str(strip_run), "--out", str(out), "--times", "4"]) == 0
    snapshots = sorted(p.name for p in out.glob("fields_*.png"))
    # Every level of the tiny strip runs past t = 4 and writes fields every 2.
    assert snapshots == [
        "fields_level_00_t4.png",
        "fields_level_01_t4.png",
        "fields_level_02_t4.png",
    ]


def test_a_time_no_level_reached_is_an_error(strip_run, tmp_path, capsys):
    assert main(["plot", str(strip_run), "--out", str(tmp_path), "--times", "1000"]) == 2
    err = capsys.readouterr().err
    assert "no fields at t = 1000" in err and "level_01" in err


def test_python_api_draws_every_level(strip_run, tmp_path):
    from softfoam_app.io.plots import plot_results

    paths = plot_results(strip_run, out=tmp_path, levels="all")
    levels = {p.name.split("_t")[0] for p in paths if p.name.startswith("fields_")}
    assert levels == {"fields_level_00", "fields_level_01", "fields_level_02"}


def test_missing_folder(tmp_path, capsys):
    missing = tmp_path / "nothing_here"
    assert main(["plot", str(missing)]) == 2
    err = capsys.readouterr().err
    assert str(missing) in err and "no such results folder" in err


def test_folder_without_summary(tmp_path, capsys):
    assert main(["plot", str(tmp_path)]) == 2
    err = capsys.readouterr().err
    assert f"{tmp_path / 'summary.json'}: missing" in err


@pytest.mark.parametrize(
    "content, message",
    [
        (None, "not valid JSON"),  # truncated
        ('{"levels": [{"stretch": 2.0}]}', "levels: missing or without stretch"),
        ("[1, 2]", "not a softfoam summary"),
    ],
)
def test_corrupt_summary(strip_copy, capsys, content, message):
    path = strip_copy / "summary.json"
    if content is None:
        content = path.read_text()[: len(path.read_text()) // 2]
    path.write_text(content)
    assert main(["plot", str(strip_copy)]) == 2
    err = capsys.readouterr().err
    assert f"{path}: " in err and message in err
    assert len(err.strip().splitlines()) == 1


@pytest.mark.parametrize(
    "name, message",
    [
        ("fields.h5", "not a readable HDF5 file"),
        ("fields.xdmf", "not valid XDMF"),
        ("history.csv", "corrupt or truncated"),
    ],
)
def test_truncated_level_file(strip_copy, capsys, name, message):
    path = strip_copy / "level_01" / name
    data = path.read_bytes()
    path.write_bytes(data[: len(data) // 2 + 7])  # mid-line for the CSV
    assert main(["plot", str(strip_copy)]) == 2
    err = capsys.readouterr().err
    assert str(path) in err and message in err


def test_missing_history(strip_copy, capsys):
    path = strip_copy / "level_00" / "history.csv"
    path.unlink()
    assert main(["plot", str(strip_copy)]) == 2
    assert f"{path}: missing" in capsys.readouterr().err


def test_run_without_fields_still_plots_the_measurements(strip_copy):
    for xdmf in strip_copy.glob("level_*/fields.*"):
        xdmf.unlink()
    assert main(["plot", str(strip_copy)]) == 0
    assert sorted(p.name for p in (strip_copy / "figures").iterdir()) == [
        "G_v.png",
        "crack_tip.png",
    ]


def test_scene_figures_are_redrawn_from_the_summary(tmp_path, capsys):
    stretch = [1.0 + 0.1 * i for i in range(20)]
    summary = {
        "scene": "uniaxial",
        "status": "done",
        "figures": [
            {
                "file": "stress_stretch.png",
                "title": "uniaxial",
                "x_label": "stretch",
                "y_label": "nominal stress",
                "series": [
                    {"label": "loading", "x": stretch, "y": [s - 1 / s**2 for s in stretch]},
                    {
                        "label": "unloading",
                        "x": stretch,
                        "y": [0.8 * (s - 1 / s**2) for s in stretch],
                        "style": "--",
                    },
                ],
            }
        ],
    }
    (tmp_path / "summary.json").write_text(json.dumps(summary))
    assert main(["plot", str(tmp_path)]) == 0
    assert_sensible_png(tmp_path / "figures" / "stress_stretch.png")
    summary["figures"] = [{"file": "broken.png"}]
    (tmp_path / "summary.json").write_text(json.dumps(summary))
    assert main(["plot", str(tmp_path)]) == 2
    assert "figures[0]" in capsys.readouterr().err


def test_lattice_figures(tmp_path):
    from softfoam_app.io.plots import plot_results

    res = tmp_path / "res"
    assert (
        main(
            [
                "run",
                str(CASES / "tiny_honeycomb.yaml"),
                "--out",
                str(res),
                "--quiet",
                "--set",
                f"mesh.cache_dir={tmp_path / 'meshes'}",
                "--set",
                "loading.hold_stretches=[3.6]",
            ]
        )
        == 0
    )
    paths = plot_results(res)
    names = [p.name for p in paths]
    assert names[:2] == ["G_v.png", "crack_tip.png"]
    assert any(n.startswith("fields_level_00_t") for n in names)
    for path in paths:
        assert_sensible_png(path)


def test_a_uniaxial_scene_gets_its_stress_stretch_curves_back(tmp_path):
    res = tmp_path / "res"
    assert (
        main(
            [
                "run",
                str(Path(__file__).parents[2] / "cases" / "dn_gel_uniaxial.yaml"),
                "--out",
                str(res),
                "--set",
                "second_network_moduli=[0.5, 0.05]",
            ]
        )
        == 0
    )
    assert main(["plot", str(res), "--out", str(tmp_path / "figs")]) == 0
    stored = json.loads((res / "summary.json").read_text())["figures"]
    names = sorted(p.name for p in (tmp_path / "figs").iterdir())
    assert names == sorted(f["file"] for f in stored) and "stress_stretch.png" in names
    for name in names:
        assert_sensible_png(tmp_path / "figs" / name)


def test_a_dataset_the_xdmf_names_but_the_h5_lacks(strip_copy, capsys):
    xdmf = strip_copy / "level_01" / "fields.xdmf"
    xdmf.write_text(xdmf.read_text().replace("/Function/phi/24<", "/Function/phi/gone<"))
    assert main(["plot", str(strip_copy)]) == 2
    err = capsys.readouterr().err
    assert "fields.h5: no dataset /Function/phi/gone" in err and "fields.xdmf" in err


def test_a_time_written_twice_is_drawn_once(strip_copy):
    """A resumed level may append its own collections: they merge, the last write wins."""
    from softfoam_app.io.plots import FieldSeries

    xdmf = strip_copy / "level_01" / "fields.xdmf"
    text = xdmf.read_text()
    start = text.index('<Grid Name="phi" GridType="Collection"')
    end = text.index("</Grid>\n    </Grid>", start) + len("</Grid>\n    </Grid>")
    xdmf.write_text(text[:end] + "\n    " + text[start:end] + text[end:])
    series = FieldSeries(xdmf)
    assert len(series.series["phi"]) == 2 * len(series.times)
    assert len(set(series.times)) == len(series.times)
    assert main(["plot", str(strip_copy)]) == 0
