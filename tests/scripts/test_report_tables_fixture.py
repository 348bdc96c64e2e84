"""report_tables.py on the committed fixture run, in-process (issue 18: test_report.py
checks the page through report.py as a subprocess, which mutmut cannot attribute). The
fixture's times and errors are round numbers by construction (make_fixture.py: soft
gouraud 1 ms per 64x64 seed triangle, phong x1.25, ea x1.5 at 64x64 and x1.625 at 128x128;
lavapipe phong x1.1, ea x1.21 of gouraud; ...), so each value below is a short division."""
from __future__ import annotations

import math
import sys
from pathlib import Path

import numpy as np
import pandas as pd
import pytest

from conftest import FIXTURE, SCRIPTS

sys.path.insert(0, str(SCRIPTS))
import report_tables as rt  # noqa: E402
import sweep_tables as st  # noqa: E402


@pytest.fixture(scope="module")
def run() -> st.Run:
    return st.load_run(FIXTURE)


@pytest.fixture(scope="module")
def cells(run) -> pd.DataFrame:
    c = rt.cell_table(run.summary, run.errors)
    c["flip_mean"] = math.nan  # report.py adds FLIP from the images
    return c


def test_names_of_images_and_references():
    assert rt.level_str("2") == "L2" and rt.level_str("") == "Lnone"
    assert rt.image_stem("soft", "ea", "sphere", "", 64, 48) == "soft_ea_sphere_Lnone_64x48"
    assert rt.ref_stem("exact", "sphere", "3", 8, 4) == "ref_exact_sphere_L3_8x4"
    assert rt.implementation_reference("ea") == "ea-direct"
    assert rt.implementation_reference("phong") == "phong-f64"
    assert rt.implementation_reference("taylor") == "taylor-f64"


def test_judged_by_the_dense_bias_bound():
    assert rt.judged("exact", math.nan, 1e-3) == ""
    assert rt.judged("dense", 9.9e-5, 1e-3) == ""
    assert rt.judged("dense", 1e-4, 1e-3) == ("not judged: the dense reference's bias bound "
                                              "0.0001 is not under a tenth of the target (0.0001)")
    assert rt.judged("dense", math.nan, 1e-3).startswith("not judged: ")


def test_cell_table_rows_order_and_reference(cells):
    # 56 summary rows, one failed (lavapipe ea sphere, VK_ERROR_DEVICE_LOST).
    assert len(cells) == 55
    head = cells[["scene", "resolution", "backend", "interp", "ms_median", "reference", "rmse"]]
    assert head.head(4).values.tolist() == [
        ["seed-triangle", "64x64", "lavapipe", "ea", 0.605, "dense", 0.000505],
        ["seed-triangle", "64x64", "lavapipe", "gouraud", 0.5, "dense", 0.0101],
        ["seed-triangle", "64x64", "lavapipe", "phong", 0.55, "dense", 0.000202],
        ["seed-triangle", "64x64", "soft", "ea", 1.5, "dense", 0.0005]]
    assert cells.index.tolist() == list(range(55))
    assert cells.columns.tolist()[-8:] == ["reference", "rmse", "coverage_mismatch_px",
                                           "ref_level", "ref_bias_rmse", "pixels", "resolution",
                                           "flip_mean"]
    assert cells["pixels"].dtype.kind == "i"
    # sorted by pixels, not by the resolution's text ("128x128" < "64x64")
    seed = cells[cells["scene"] == "seed-triangle"]
    assert seed["pixels"].tolist() == sorted(seed["pixels"].tolist())
    assert seed["pixels"].iloc[0] == 4096 and seed["pixels"].iloc[-1] == 16384
    assert set(cells[cells["scene"] == "sphere"]["reference"]) == {"exact"}


def test_ratio_tables_of_the_fixture(run):
    agg, detail = rt.ratio_tables(run.summary)
    assert agg.columns.tolist() == ["backend", "resolution", "threads", "ea/phong", "ea/gouraud",
                                    "groups"]
    assert agg[["backend", "resolution", "groups"]].values.tolist() == [
        ["lavapipe", "64x64", 4], ["lavapipe", "128x128", 3], ["soft", "64x64", 4],
        ["soft", "128x128", 4]]
    # lavapipe: 0.605 / 0.55 = 1.1, 0.605 / 0.5 = 1.21; soft 64: 1.5 / 1.25, 1.5 / 1.0;
    # soft 128: 4.875 / 3.75 = 1.3, 4.875 / 3.0 = 1.625
    assert agg["ea/phong"].tolist() == pytest.approx([1.1, 1.1, 1.2, 1.3])
    assert agg["ea/gouraud"].tolist() == pytest.approx([1.21, 1.21, 1.5, 1.625])
    assert detail.columns.tolist() == ["backend", "device", "scene", "mesh_level", "resolution",
                                       "threads", "ea/phong", "ea/gouraud"]
    assert len(detail) == 15
    assert detail.iloc[0][["backend", "scene", "mesh_level", "resolution"]].tolist() == [
        "lavapipe", "seed-triangle", "", "128x128"]


def test_ratio_tables_order_of_contenders_and_empty():
    rows = [dict(backend="soft", device="cpu", interp=i, scene="s", mesh_level="1", width="8",
                 height="8", threads="1", ms_median=ms, error="")
            for i, ms in (("gouraud", 1.0), ("phong", 2.0), ("quadratic", 3.0), ("taylor", 4.0),
                          ("ea", 5.0))]
    agg, detail = rt.ratio_tables(pd.DataFrame(rows))
    assert [c for c in agg.columns if "/" in c] == ["ea/phong", "ea/gouraud", "taylor/phong",
                                                    "taylor/gouraud", "quadratic/phong",
                                                    "quadratic/gouraud"]
    assert agg.iloc[0][["ea/phong", "taylor/gouraud", "quadratic/phong"]].tolist() == [2.5, 4.0, 1.5]
    agg, detail = rt.ratio_tables(pd.DataFrame(rows[:2]))
    assert agg.empty and detail.empty


def test_cost_table_of_the_fixture(cells):
    cost = rt.cost_table(cells)
    assert cost.columns.tolist() == ["scene", "resolution", "threads", "target_rmse", "interp",
                                     "mesh_level", "backend", "device", "ms_median", "rmse",
                                     "flip_mean", "coverage_mismatch_px", "reference",
                                     "ref_bias_rmse", "note"]
    got = cost[["scene", "resolution", "target_rmse", "interp", "mesh_level", "backend",
                "ms_median"]].astype(object).fillna("-").values.tolist()
    assert got == [
        ["seed-triangle", "64x64", "<= 1/255", "not judged", "-", "-", "-"],
        ["seed-triangle", "64x64", "<= 1/1000", "not judged", "-", "-", "-"],
        ["seed-triangle", "128x128", "<= 1/255", "not judged", "-", "-", "-"],
        ["seed-triangle", "128x128", "<= 1/1000", "not judged", "-", "-", "-"],
        ["sphere", "64x64", "<= 1/255", "ea", "1", "lavapipe", 1.21],
        ["sphere", "64x64", "<= 1/1000", "ea", "2", "lavapipe", 2.42],
        ["sphere", "128x128", "<= 1/255", "phong", "2", "lavapipe", 6.6],
        ["sphere", "128x128", "<= 1/1000", "ea", "2", "lavapipe", 7.26]]
    assert cost.loc[0, "note"] == ("not judged: the dense reference's bias bound 0.01 is not "
                                   "under a tenth of the target (0.000392)")
    assert cost.loc[0, "ref_bias_rmse"] == 0.01 and math.isnan(cost.loc[4, "ref_bias_rmse"])
    assert cost.loc[4, "note"] == "" and cost.loc[4, "reference"] == "exact"
    assert cost["threads"].tolist() == ["2"] * 8


def test_cost_table_none_meets_and_only_surface_references(cells):
    c = cells[cells["scene"] == "sphere"].copy()
    c["rmse"] = 1 / 255  # exactly the target: meets it
    cost = rt.cost_table(pd.concat([c, c.assign(reference="phong-f64", rmse=0.0)]))
    assert cost["interp"].tolist()[0::2] == ["gouraud", "gouraud"]  # the fastest at <= 1/255
    assert cost["interp"].tolist()[1::2] == ["none meets the target"] * 2
    assert cost["note"].tolist() == [""] * 4


def test_headline_table_of_the_fixture(cells):
    h = rt.headline_table(cells)
    assert h.columns.tolist() == [
        "scene", "backend", "resolution", "threads", "mesh_level", "triangles", "reference",
        "ms_ea", "ms_ea-direct", "ms_gouraud", "ms_phong", "rmse_ea", "rmse_ea-direct",
        "rmse_gouraud", "rmse_phong", "ea/phong", "ea-direct/phong", "gouraud/phong"]
    assert h[["scene", "backend", "resolution", "mesh_level", "triangles", "reference"]
             ].values.tolist() == [
        ["seed-triangle", "lavapipe", "128x128", "", 1, "dense"],
        ["seed-triangle", "soft", "128x128", "", 1, "dense"],
        ["sphere", "lavapipe", "128x128", "1", 80, "exact"],
        ["sphere", "lavapipe", "128x128", "2", 320, "exact"],
        ["sphere", "lavapipe", "128x128", "3", 1280, "exact"],
        ["sphere", "soft", "128x128", "1", 80, "exact"],
        ["sphere", "soft", "128x128", "2", 320, "exact"],
        ["sphere", "soft", "128x128", "3", 1280, "exact"]]
    soft = h.iloc[5]
    assert soft[["ms_ea", "ms_ea-direct", "ms_gouraud", "ms_phong"]].tolist() == [9.75, 24.0, 6.0, 7.5]
    assert soft[["rmse_ea", "rmse_gouraud", "rmse_phong"]].tolist() == [0.0036, 0.02, 0.0044]
    assert soft[["ea/phong", "ea-direct/phong", "gouraud/phong"]].tolist() == pytest.approx([1.3, 3.2, 0.8])
    assert math.isnan(h.iloc[2]["ms_ea"])  # the failed lavapipe ea cell
    assert h["triangles"].dtype.kind == "i"
    assert h.index.tolist() == list(range(8)) and h["threads"].tolist() == ["2"] * 8
    assert rt.headline_table(cells.iloc[0:0]).columns.tolist()[:7] == [
        "scene", "backend", "resolution", "threads", "mesh_level", "triangles", "reference"]


def test_headline_prefers_1024_and_the_most_threads(cells):
    c = cells[(cells["scene"] == "sphere") & (cells["backend"] == "soft")
              & (cells["mesh_level"] == "1")].copy()
    big = c[c["resolution"] == "64x64"].assign(resolution="1024x1024", pixels=1 << 20,
                                               ms_median=99.0)
    more = c[c["resolution"] == "64x64"].assign(threads="4", ms_median=7.0)
    huge = c[c["resolution"] == "64x64"].assign(resolution="2048x2048", pixels=1 << 22,
                                                ms_median=5.0)
    h = rt.headline_table(pd.concat([c, big, huge]))
    assert h["resolution"].tolist() == ["1024x1024"] and h["ms_phong"].tolist() == [99.0]
    h = rt.headline_table(pd.concat([c, more]))
    assert h["threads"].tolist() == ["4"] and h["resolution"].tolist() == ["64x64"]


def test_bias_and_implementation_tables_of_the_fixture(run):
    b = rt.bias_table(run.errors)
    assert b.values.tolist() == [
        ["seed-triangle", "64x64", "", 1.0, 0.0005, 0.01, 0.01, "no", "no"],
        ["seed-triangle", "128x128", "", 1.0, 0.0005, 0.01, 0.01, "no", "no"]]
    assert b.columns.tolist() == ["scene", "resolution", "ref_level", "ref_triangles",
                                  "bias_ea_rmse", "bias_gouraud_rmse", "bias_bound",
                                  "judges <= 1/255", "judges <= 1/1000"]
    assert b.index.tolist() == [0, 1]
    e = run.errors.copy()
    e["ref_bias_rmse"] = e["ref_bias_rmse"].replace("0.01", "1e-5")
    assert rt.bias_table(e)["judges <= 1/1000"].tolist() == ["yes", "yes"]
    assert rt.bias_table(run.errors[run.errors["reference"] == "exact"]).empty
    imp = rt.implementation_table(run.errors)
    assert imp.columns.tolist() == ["scene", "backend", "interp", "reference", "cells",
                                    "rmse_max", "max_abs_max", "rmse_median"]
    assert imp[["scene", "backend", "interp", "reference", "cells"]].values.tolist() == [
        ["seed-triangle", "lavapipe", "ea", "ea-direct", 2],
        ["seed-triangle", "lavapipe", "phong", "phong-f64", 2],
        ["seed-triangle", "soft", "ea", "ea-direct", 2],
        ["seed-triangle", "soft", "phong", "phong-f64", 2],
        ["sphere", "lavapipe", "ea", "ea-direct", 5],
        ["sphere", "lavapipe", "phong", "phong-f64", 6],
        ["sphere", "soft", "ea", "ea-direct", 6],
        ["sphere", "soft", "phong", "phong-f64", 6]]
    assert imp.loc[0, ["rmse_max", "max_abs_max", "rmse_median"]].tolist() == [3e-4, 1.2e-3, 3e-4]
    empty = rt.implementation_table(run.errors[run.errors["reference"] == "exact"])
    assert empty.empty and empty.columns.tolist() == imp.columns.tolist()


def test_bias_table_rows_order_and_first_row():
    """Dense rows only (a phong-f64 row with a bias column is not the reference's), the
    first row of each (scene, size), sorted by scene then pixels (64x16 = 1024 px before
    16x128 = 2048 before 256x32 = 8192), whatever the order of the file."""
    def row(scene, w, h, bias, ref="dense", ea=1e-5):
        return dict(scene=scene, width=w, height=h, reference=ref, ref_level="4",
                    ref_triangles="5120", ref_bias_rmse=bias, ref_bias_ea_rmse=ea,
                    ref_bias_gouraud_rmse="2e-5", interp="ea", error="")
    e = pd.DataFrame([row("b", "256", "32", "2e-5"), row("b", "16", "128", "2e-5"),
                      row("b", "64", "16", "2e-5"), row("b", "64", "16", "9", ea=7.0),
                      row("a", "8", "8", "1e-3"), row("a", "4", "4", "", ref="dense"),
                      row("c", "8", "8", "1e-6", ref="phong-f64")])
    b = rt.bias_table(e)
    assert b[["scene", "resolution"]].values.tolist() == [["a", "8x8"], ["b", "64x16"],
                                                          ["b", "16x128"], ["b", "256x32"]]
    assert b["bias_ea_rmse"].tolist() == [1e-5] * 4 and b["bias_bound"].tolist()[1] == 2e-5
    assert b["ref_level"].tolist() == ["4"] * 4 and b["ref_triangles"].tolist() == [5120] * 4
    assert b["judges <= 1/255"].tolist() == ["no", "yes", "yes", "yes"]
    assert b["judges <= 1/1000"].tolist() == ["no", "yes", "yes", "yes"]


def test_with_ref_columns_and_helpers(run):
    e = rt.with_ref_columns(run.errors[["scene", "reference", "rmse"]])
    assert e["ref_triangles"].isna().all() and e["ref_level"].eq("").all()
    assert e["coverage_mismatch_px"].isna().all() and e["skipped_px"].isna().all()
    odd = rt.with_ref_columns(pd.DataFrame(dict(ref_triangles=["", "12", "n/a"],
                                                ref_level=["", "3", ""])))
    assert odd["ref_triangles"].tolist()[1] == 12.0 and odd["ref_triangles"].isna().tolist() == [
        True, False, True]
    assert odd["ref_level"].tolist() == ["", "3", ""]
    full = rt.with_ref_columns(run.errors)
    assert full["ref_bias_rmse"].dropna().tolist()[:1] == [0.01]
    df = pd.DataFrame(dict(threads=["1", "4", "4", "2"], v=[3, 1, 2, 9],
                           backend=["b", "a", "a", "b"], interp=["x", "y", "x", "x"]))
    assert rt.max_threads(df)["v"].tolist() == [1, 2]
    assert rt.largest(df, "v") == 9
    assert [(b, i, len(g)) for b, i, g in rt.series(df)] == [("a", "x", 1), ("a", "y", 1),
                                                             ("b", "x", 2)]


def test_stability_table(tmp_path):
    assert rt.find_stability(tmp_path) is None
    (tmp_path / "stability").mkdir()
    p = tmp_path / "stability" / "stability.csv"
    p.write_text("method,precision,span_px,angle_rad,max_err,rms_err\nrecurrence,f32,16,0.1,1e-6,nan\n")
    assert rt.find_stability(tmp_path) == p
    (tmp_path / "stability.csv").write_text("x\n")
    assert rt.find_stability(tmp_path) == tmp_path / "stability.csv"
    df = rt.read_stability(p)
    assert df.loc[0, "span_px"] == 16 and df.loc[0, "max_err"] == 1e-6
    assert math.isnan(df.loc[0, "rms_err"]) and df.loc[0, "method"] == "recurrence"
    p.write_text("method,precision,span_px,angle_rad,max_err,rms_err\nr,f32,16,0.1,1e-6,x\n")
    with pytest.raises(st.BadInput) as e:
        rt.read_stability(p)
    assert str(e.value) == f"{p}: line 2: rms_err 'x' is not a number"
    p.write_text("method,span_px,angle_rad\nr,1,2\n")
    with pytest.raises(st.BadInput) as e:
        rt.read_stability(p)
    assert str(e.value) == f"{p}: missing columns: precision, max_err, rms_err"


def test_write_csvs(tmp_path):
    rt.write_csvs(tmp_path, {"a": pd.DataFrame(dict(x=[1, 2])), "b": pd.DataFrame(dict(y=["q"]))})
    assert (tmp_path / "a.csv").read_text() == "x\n1\n2\n"
    assert (tmp_path / "b.csv").read_text() == "y\nq\n"
