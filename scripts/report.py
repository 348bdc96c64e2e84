#!/usr/bin/env python3
"""Turn a shadebench sweep directory into DIR/report/index.html with PNG figures (issue 7).

    report.py DIR [--out OUT] [--grid-scene NAME]

Reads only DIR's SPEC §6 tables (summary.csv, errors.csv), meta.json, the optional
stability table (DIR/stability.csv or DIR/stability/stability.csv) and saved images
(DIR/images/*.png, *.npy). Beside index.html it writes each table as CSV too, so tests and
other tools can read the numbers the page shows.

Error axis: per scene one reference is used for the speed/error plots and the cost table:
`exact` where the scene has it (analytic shapes), else `phong-f64`, else `ea-direct`.
"""
from __future__ import annotations

import argparse
import html
import json
import math
import re
import sys
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import matplotlib.ticker as mticker  # noqa: E402
import numpy as np  # noqa: E402
import pandas as pd  # noqa: E402

sys.path.insert(0, str(Path(__file__).resolve().parent))
from gate import BadInput, CELL_COLS, read_meta, read_table  # noqa: E402

TARGETS = [("1/255", 1 / 255), ("1/1000", 1 / 1000)]
REFERENCE_PREFERENCE = ["exact", "phong-f64", "ea-direct"]
GRID_INTERPS = ["gouraud", "phong", "ea"]
INTERP_MARKERS = {"gouraud": "s", "phong": "o", "ea": "^", "ea-direct": "v"}
INTERP_COLORS = {"gouraud": "tab:orange", "phong": "tab:blue", "ea": "tab:green",
                 "ea-direct": "tab:purple"}
BACKEND_LINES = {"soft": "-", "lavapipe": "--", "vulkan": ":"}
SPEC_BOUND = 1e-4  # SPEC §3: every soft interpolant within 1e-4 of its float64 definition


@dataclass
class Report:
    """What the page shows, in order: (title, html) sections, and the notes to the reader."""
    sections: list[tuple[str, str]] = field(default_factory=list)
    notes: list[str] = field(default_factory=list)
    figures: list[str] = field(default_factory=list)


# ---------------------------------------------------------------------------------------
# Tables


def level_str(level: str) -> str:
    return f"L{level}" if level else "Lnone"


def image_stem(backend: str, interp: str, scene: str, level: str, w: int, h: int) -> str:
    """SPEC-agreed name of a saved image, without suffix; backend 'ref_<reference>'."""
    return f"{backend}_{interp}_{scene}_{level_str(level)}_{w}x{h}"


def ref_stem(reference: str, scene: str, level: str, w: int, h: int) -> str:
    return f"ref_{reference}_{scene}_{level_str(level)}_{w}x{h}"


def load_gray(path: Path) -> np.ndarray:
    from PIL import Image

    return np.asarray(Image.open(path).convert("L"), dtype=np.float32) / 255.0


def mean_flip(test_png: Path, ref_png: Path) -> float:
    """Mean LDR-FLIP of two 8-bit gray images, their values taken as sRGB-encoded."""
    import flip_evaluator

    ref, test = load_gray(ref_png), load_gray(test_png)
    if ref.shape != test.shape:
        return math.nan
    rgb = lambda a: np.ascontiguousarray(np.repeat(a[:, :, None], 3, axis=2))  # noqa: E731
    _, mean, _ = flip_evaluator.evaluate(rgb(ref), rgb(test), "LDR", inputsRGB=True,
                                         applyMagma=False, computeMeanError=True)
    return float(mean)


def add_flip(errors: pd.DataFrame, image_dir: Path) -> pd.DataFrame:
    """errors + flip_mean (NaN where the cell's or the reference's PNG was not saved)."""
    out = errors.copy()
    values = []
    for _, r in errors.iterrows():
        w, h = int(r["width"]), int(r["height"])
        test = image_dir / (image_stem(r["backend"], r["interp"], r["scene"], r["mesh_level"],
                                       w, h) + ".png")
        ref = image_dir / (ref_stem(r["reference"], r["scene"], r["mesh_level"], w, h) + ".png")
        ok = r["error"] == "" and test.is_file() and ref.is_file()
        values.append(mean_flip(test, ref) if ok else math.nan)
    out["flip_mean"] = values
    return out


def primary_reference(errors: pd.DataFrame) -> dict[str, str]:
    """scene -> the reference its speed/error figures and cost table use."""
    chosen = {}
    for scene, g in errors.groupby("scene"):
        refs = set(g["reference"])
        chosen[scene] = next((r for r in REFERENCE_PREFERENCE if r in refs), sorted(refs)[0])
    return chosen


def cell_table(summary: pd.DataFrame, errors: pd.DataFrame) -> pd.DataFrame:
    """One row per successful cell: timing + its primary reference's rmse and flip_mean."""
    chosen = primary_reference(errors)
    prim = errors[errors["reference"] == errors["scene"].map(chosen)]
    prim = prim[prim["error"] == ""][CELL_COLS + ["reference", "rmse", "flip_mean"]]
    ok = summary[summary["error"] == ""]
    cells = ok.merge(prim, on=CELL_COLS, how="left")
    cells["pixels"] = cells["width"].astype(int) * cells["height"].astype(int)
    cells["resolution"] = cells["width"] + "x" + cells["height"]
    return cells.sort_values(["scene", "pixels", "backend", "interp", "triangles"],
                             ignore_index=True)


def cost_table(cells: pd.DataFrame) -> pd.DataFrame:
    """Per scene, resolution and threads: the cheapest cell meeting each RMSE target."""
    rows = []
    keys = ["scene", "resolution", "threads"]
    for (scene, res, threads), g in cells.groupby(keys, sort=False):
        for label, target in TARGETS:
            meets = g[g["rmse"] <= target].sort_values(["ms_median", "triangles"])
            base = {"scene": scene, "resolution": res, "threads": threads,
                    "target_rmse": f"<= {label}"}
            if meets.empty:
                rows.append(base | {"interp": "none meets the target"})
                continue
            best = meets.iloc[0]
            rows.append(base | {k: best[k] for k in ("interp", "mesh_level", "backend", "device",
                                                     "ms_median", "rmse", "flip_mean",
                                                     "reference")})
    return pd.DataFrame(rows)


def geomean(x: pd.Series) -> float:
    return float(np.exp(np.log(x).mean()))


def ratio_tables(summary: pd.DataFrame) -> tuple[pd.DataFrame, pd.DataFrame]:
    """ea/phong and ea/gouraud median-time ratios within the run: per group of cells that
    differ only in interp, and their geometric mean per backend, resolution and threads."""
    ok = summary[summary["error"] == ""]
    group = [c for c in CELL_COLS if c != "interp"]
    med = ok.pivot_table(index=group, columns="interp", values="ms_median", aggfunc="first")
    detail = pd.DataFrame(index=med.index)
    for den in ("phong", "gouraud"):
        if "ea" in med and den in med:
            detail[f"ea/{den}"] = med["ea"] / med[den]
    detail = detail.dropna(how="all").reset_index()
    if detail.empty:
        return detail, detail
    detail["resolution"] = detail["width"] + "x" + detail["height"]
    cols = [c for c in ("ea/phong", "ea/gouraud") if c in detail]
    agg = (detail.groupby(["backend", "resolution", "threads"], sort=True)
           .agg(**{c: (c, lambda s: geomean(s.dropna())) for c in cols},
                groups=(cols[0], lambda s: int(s.notna().sum())))
           .reset_index())
    px = agg["resolution"].map(lambda r: int(r.split("x")[0]) * int(r.split("x")[1]))
    agg = agg.assign(_px=px).sort_values(["backend", "_px", "threads"]).drop(columns="_px")
    detail_cols = ["backend", "device", "scene", "mesh_level", "resolution", "threads"] + cols
    return agg.reset_index(drop=True), detail[detail_cols]


def fit_slope(x: np.ndarray, y: np.ndarray) -> float:
    """Least-squares slope of log y against log x (NaN under two distinct x)."""
    good = (x > 0) & (y > 0) & np.isfinite(x) & np.isfinite(y)
    if len(np.unique(x[good])) < 2:
        return math.nan
    return float(np.polyfit(np.log(x[good]), np.log(y[good]), 1)[0])


def series(df: pd.DataFrame) -> list[tuple[str, str, pd.DataFrame]]:
    return [(b, i, g) for (b, i), g in df.groupby(["backend", "interp"], sort=True)]


def largest(cells: pd.DataFrame, col: str) -> Any:
    return cells.sort_values(col).iloc[-1][col]


def max_threads(df: pd.DataFrame) -> pd.DataFrame:
    t = df["threads"].astype(int)
    return df[t == t.max()]


# ---------------------------------------------------------------------------------------
# Figures


def slug(text: str) -> str:
    return re.sub(r"[^A-Za-z0-9_.-]+", "_", text)


def save(fig: plt.Figure, out: Path, name: str, rep: Report) -> str:
    fig.savefig(out / name, dpi=110, bbox_inches="tight")
    plt.close(fig)
    rep.figures.append(name)
    return name


def pareto(points: list[tuple[float, float]]) -> list[tuple[float, float]]:
    """Points no other point beats on both time and error (both minimised)."""
    front, best = [], math.inf
    for ms, err in sorted(points):
        if err < best:
            front.append((ms, err))
            best = err
    return front


def label_of(backend: str, interp: str) -> str:
    return f"{backend} {interp}"


def style(backend: str, interp: str) -> dict[str, Any]:
    """The same series looks the same in every figure: colour and marker by interpolant,
    line style by backend."""
    return {"color": INTERP_COLORS.get(interp, "tab:gray"),
            "marker": INTERP_MARKERS.get(interp, "o"),
            "linestyle": BACKEND_LINES.get(backend, "-.")}


def fig_speed_error(cells: pd.DataFrame, scene: str, out: Path, rep: Report) -> str:
    data = max_threads(cells[cells["scene"] == scene])
    resolutions = sorted(data["resolution"].unique(), key=lambda r: int(r.split("x")[0]))
    metrics = [("rmse", "RMSE of shade vs reference (shade units, log)")]
    if data["flip_mean"].notna().any():
        metrics.append(("flip_mean", "mean FLIP vs reference (unitless, log)"))
    fig, axes = plt.subplots(len(metrics), len(resolutions), squeeze=False, layout="constrained",
                             figsize=(5.2 * len(resolutions), 4.2 * len(metrics)))
    ref = data["reference"].dropna().iloc[0] if data["reference"].notna().any() else "?"
    for col, res in enumerate(resolutions):
        at = data[data["resolution"] == res]
        for row, (metric, ylabel) in enumerate(metrics):
            ax = axes[row][col]
            pts = []
            for backend, interp, g in series(at):
                g = g[g[metric] > 0].sort_values("triangles")
                if g.empty:
                    continue
                ax.plot(g["ms_median"], g[metric], label=label_of(backend, interp),
                        **style(backend, interp))
                for _, r in g.iterrows():
                    ax.annotate(level_str(r["mesh_level"]), (r["ms_median"], r[metric]),
                                fontsize=7, xytext=(3, 3), textcoords="offset points")
                pts += list(zip(g["ms_median"], g[metric]))
            front = pareto(pts)
            if front:
                fx, fy = zip(*front)
                ax.step(fx, fy, where="post", color="black", linewidth=1, alpha=0.6)
                ax.scatter(fx, fy, s=120, facecolors="none", edgecolors="black",
                           label="Pareto front")
            if metric == "rmse":
                for label, target in TARGETS:
                    ax.axhline(target, color="grey", linestyle=":", linewidth=1)
                    ax.annotate(f"RMSE {label}", (0.01, target), xycoords=("axes fraction",
                                "data"), fontsize=7, color="grey")
            ax.set_xscale("log")
            ax.set_yscale("log")
            # A narrow log range labels its minor ticks too, and they overlap.
            ax.xaxis.set_minor_formatter(mticker.NullFormatter())
            ax.set_xlabel("frame time, median (ms, log)")
            ax.set_ylabel(ylabel)
            ax.set_title(f"{scene} {res}, ref {ref}")
            ax.grid(True, which="both", alpha=0.3)
            if pts:
                ax.legend(fontsize=7)
            else:
                ax.set_axis_off()  # an empty frame with log axes would read as data
                ax.text(0.5, 0.5, f"{scene} {res}: no {metric} values\n(the sweep saved no "
                        "images of this size)", ha="center", va="center", transform=ax.transAxes,
                        fontsize=9, color="grey")
    return save(fig, out, f"speed_error_{slug(scene)}.png", rep)


def scaling_panel(ax: plt.Axes, data: pd.DataFrame, versus: str, held: str, scene: str,
                  slopes: list[dict[str, Any]]) -> None:
    """Median time against `versus` (triangles or pixels), one fitted slope per series."""
    for backend, interp, g in series(data):
        g = g.sort_values(versus)
        s = fit_slope(g[versus].to_numpy(float), g["ms_median"].to_numpy(float))
        slopes.append({"scene": scene, "versus": versus, "held": held, "backend": backend,
                       "interp": interp, "points": len(g), "slope": s})
        ax.plot(g[versus], g["ms_median"], **style(backend, interp),
                label=f"{label_of(backend, interp)}: slope {s:.2f}")
    ax.set_xscale("log")
    ax.set_yscale("log")
    ax.set_xlabel("triangles (count, log)" if versus == "triangles"
                  else "pixels (W x H, log)")
    ax.set_ylabel("frame time, median (ms, log)")
    ax.set_title(f"{scene}, {held}")
    ax.grid(True, which="both", alpha=0.3)
    ax.legend(fontsize=7)


def fig_scaling(cells: pd.DataFrame, scene: str, out: Path, rep: Report,
                slopes: list[dict[str, Any]]) -> str | None:
    """Time against triangles (at the largest resolution) and against pixels (at the
    densest mesh); a panel is left out where its x takes a single value."""
    data = max_threads(cells[cells["scene"] == scene])
    res = largest(data, "pixels")
    tri = largest(data, "triangles")
    panels = []
    if data["triangles"].nunique() > 1:
        at = data[data["pixels"] == res]
        panels.append((at, "triangles", at["resolution"].iloc[0]))
    if data["pixels"].nunique() > 1:
        at = data[data["triangles"] == tri]
        held = f"{level_str(at['mesh_level'].iloc[0])}, {int(tri)} triangles"
        panels.append((at, "pixels", held))
    if not panels:
        return None
    fig, axes = plt.subplots(1, len(panels), figsize=(5.5 * len(panels), 4.2), squeeze=False,
                             layout="constrained")
    for ax, (at, versus, held) in zip(axes[0], panels):
        scaling_panel(ax, at, versus, held, scene, slopes)
    return save(fig, out, f"scaling_{slug(scene)}.png", rep)


def fig_convergence(cells: pd.DataFrame, scene: str, out: Path, rep: Report,
                    orders: list[dict[str, Any]]) -> str:
    data = max_threads(cells[cells["scene"] == scene])
    res = largest(data, "pixels")
    at = data[data["pixels"] == res]
    fig, ax = plt.subplots(figsize=(6, 4.2))
    for backend, interp, g in series(at):
        g = g[g["rmse"] > 0].sort_values("triangles")
        s = fit_slope(g["triangles"].to_numpy(float), g["rmse"].to_numpy(float))
        orders.append({"scene": scene, "resolution": at["resolution"].iloc[0],
                       "reference": g["reference"].iloc[0] if len(g) else "",
                       "backend": backend, "interp": interp, "points": len(g),
                       "order": -s})
        ax.plot(g["triangles"], g["rmse"], **style(backend, interp),
                label=f"{label_of(backend, interp)}: order {-s:.2f}")
    ax.set_xscale("log")
    ax.set_yscale("log")
    ax.set_xlabel("triangles (count, log)")
    ax.set_ylabel("RMSE of shade vs exact (shade units, log)")
    ax.set_title(f"convergence, {scene} {at['resolution'].iloc[0]} (RMSE ~ triangles^-order)")
    ax.grid(True, which="both", alpha=0.3)
    ax.legend(fontsize=7)
    return save(fig, out, f"convergence_{slug(scene)}.png", rep)


def load_shade(stem: Path) -> tuple[np.ndarray, np.ndarray] | None:
    """(shade, covered) from the .npy (unclamped) if saved, else from the 8-bit PNG."""
    npy, png = stem.with_suffix(".npy"), stem.with_suffix(".png")
    if npy.is_file():
        a = np.load(npy)
        if a.ndim == 3:
            return a[..., 0].astype(np.float64), a[..., 1] > 0.5
        return a.astype(np.float64), np.ones(a.shape, bool)
    if png.is_file():
        a = load_gray(png).astype(np.float64)
        return a, np.ones(a.shape, bool)
    return None


def pick_grid(errors: pd.DataFrame, image_dir: Path, scene: str | None) -> tuple | None:
    """The (scene, level, w, h, reference, backend) with the most grid images saved."""
    best, best_n = None, 0
    combos = errors[["scene", "mesh_level", "width", "height", "reference"]].drop_duplicates()
    for _, c in combos.iterrows():
        if scene and c["scene"] != scene:
            continue
        w, h = int(c["width"]), int(c["height"])
        if not (image_dir / (ref_stem(c["reference"], c["scene"], c["mesh_level"], w, h)
                             + ".png")).is_file():
            continue
        for backend in ("soft", "lavapipe", "vulkan"):
            n = sum((image_dir / (image_stem(backend, i, c["scene"], c["mesh_level"], w, h)
                                  + ".png")).is_file() for i in GRID_INTERPS)
            pref = REFERENCE_PREFERENCE.index(c["reference"]) \
                if c["reference"] in REFERENCE_PREFERENCE else 9
            score = n * 10 - pref
            if n and score > best_n:
                best, best_n = (c["scene"], c["mesh_level"], w, h, c["reference"], backend), score
    return best


def fig_image_grid(errors: pd.DataFrame, image_dir: Path, out: Path, rep: Report,
                   scene: str | None) -> str | None:
    pick = pick_grid(errors, image_dir, scene)
    if pick is None:
        rep.notes.append("Image grid: no saved reference image with a matching cell image "
                         f"in {image_dir}; the sweep config must ask for images.")
        return None
    sc, level, w, h, reference, backend = pick
    ref = load_shade(image_dir / ref_stem(reference, sc, level, w, h))
    panels = {i: load_shade(image_dir / image_stem(backend, i, sc, level, w, h))
              for i in GRID_INTERPS}
    diffs = {}
    for i, p in panels.items():
        if p is None:
            rep.notes.append(f"Image grid: {image_stem(backend, i, sc, level, w, h)}.png not "
                             "saved; its panel is left empty.")
        elif p[0].shape == ref[0].shape:
            both = p[1] & ref[1]
            diffs[i] = np.where(both, p[0] - ref[0], np.nan)
    vmax = max([np.nanmax(np.abs(d)) for d in diffs.values() if np.isfinite(d).any()] + [1e-6])
    fig, axes = plt.subplots(2, 4, figsize=(14, 7), layout="constrained")
    titles = [f"reference ({reference})"] + [f"{backend} {i}" for i in GRID_INTERPS]
    shades = [ref] + [panels[i] for i in GRID_INTERPS]
    im_shade = im_err = None
    for k, (title, p) in enumerate(zip(titles, shades)):
        ax = axes[0][k]
        ax.set_title(title)
        if p is None:
            ax.text(0.5, 0.5, "not saved", ha="center", va="center", transform=ax.transAxes)
        else:
            im_shade = ax.imshow(np.clip(p[0], 0, 1), cmap="gray", vmin=0, vmax=1)
        ax.set_xlabel("x (px)")
        ax.set_ylabel("y (px)")
    axes[1][0].axis("off")
    axes[1][0].text(0.5, 0.5, f"signed error\n(interp - {reference})\nshared scale +/-{vmax:.3g}",
                    ha="center", va="center", transform=axes[1][0].transAxes)
    cmap = plt.get_cmap("RdBu_r").with_extremes(bad="lightgrey")
    for k, i in enumerate(GRID_INTERPS, start=1):
        ax = axes[1][k]
        ax.set_title(f"{i} - {reference}")
        if i in diffs:
            im_err = ax.imshow(diffs[i], cmap=cmap, vmin=-vmax, vmax=vmax)
        else:
            ax.text(0.5, 0.5, "not saved", ha="center", va="center", transform=ax.transAxes)
        ax.set_xlabel("x (px)")
        ax.set_ylabel("y (px)")
    if im_shade is not None:
        fig.colorbar(im_shade, ax=list(axes[0]), label="shade (clamped to [0, 1])", shrink=0.8)
    if im_err is not None:
        fig.colorbar(im_err, ax=list(axes[1]), label="signed shade error (shade units); "
                     "grey: not covered by both", shrink=0.8)
    fig.suptitle(f"{sc} {level_str(level)} {w}x{h}")
    return save(fig, out, "image_grid.png", rep)


def find_stability(run_dir: Path) -> Path | None:
    for p in (run_dir / "stability.csv", run_dir / "stability" / "stability.csv"):
        if p.is_file():
            return p
    return None


def read_stability(path: Path) -> pd.DataFrame:
    try:
        df = pd.read_csv(path)
    except (pd.errors.ParserError, pd.errors.EmptyDataError) as exc:
        raise BadInput(f"{path}: malformed CSV ({exc})") from None
    need = ["method", "precision", "span_px", "angle_rad", "max_err", "rms_err"]
    missing = [c for c in need if c not in df.columns]
    if missing:
        raise BadInput(f"{path}: missing columns: {', '.join(missing)}")
    for c in need[2:]:
        df[c] = pd.to_numeric(df[c], errors="coerce")
    return df


def fig_stability(df: pd.DataFrame, out: Path, rep: Report) -> str:
    fig, (ax_s, ax_a) = plt.subplots(1, 2, figsize=(11, 4.2))
    angle, span = df["angle_rad"].max(), df["span_px"].max()
    for (method, precision), g in df.groupby(["method", "precision"], sort=True):
        a = g[g["angle_rad"] == angle].sort_values("span_px")
        ax_s.plot(a["span_px"], a["max_err"], marker="o", label=f"{method} {precision}")
        s = g[g["span_px"] == span].sort_values("angle_rad")
        ax_a.plot(s["angle_rad"], s["max_err"], marker="o", label=f"{method} {precision}")
    for ax in (ax_s, ax_a):
        ax.axhline(SPEC_BOUND, color="red", linestyle=":", label="SPEC §3 bound 1e-4")
        ax.set_yscale("log")
        ax.set_ylabel("max |shade error| vs exact slerp (shade units, log)")
        ax.grid(True, which="both", alpha=0.3)
        ax.legend(fontsize=7)
    ax_s.set_xscale("log")
    ax_s.set_xlabel("span length (px, log)")
    ax_s.set_title(f"span angle {angle:.4g} rad")
    ax_a.set_xlabel("span angle (rad)")
    ax_a.set_title(f"span {span:.0f} px")
    return save(fig, out, "stability.png", rep)


# ---------------------------------------------------------------------------------------
# Page


def table_html(df: pd.DataFrame, table_id: str) -> str:
    if df.empty:
        return "<p><em>none</em></p>"
    return df.to_html(index=False, na_rep="—", table_id=table_id, border=0,
                      float_format=lambda x: f"{x:.4g}", escape=True)


def img_html(name: str, alt: str) -> str:
    return f'<p><img src="{html.escape(name)}" alt="{html.escape(alt)}"></p>'


def write_csvs(out: Path, tables: dict[str, pd.DataFrame]) -> None:
    for name, df in tables.items():
        df.to_csv(out / f"{name}.csv", index=False)


def environment_html(meta: dict[str, Any] | None) -> str:
    if meta is None:
        return "<p><em>meta.json missing</em></p>"
    rows = "".join(f"<tr><th>{html.escape(str(k))}</th><td>{html.escape(str(v))}</td></tr>"
                   for k, v in meta.items() if k != "config")
    cfg = html.escape(json.dumps(meta.get("config"), indent=2))
    return (f'<table id="environment">{rows}</table>'
            f"<details><summary>sweep config</summary><pre>{cfg}</pre></details>")


PAGE = """<!doctype html>
<html lang="en"><head><meta charset="utf-8"><title>shadebench report: {title}</title>
<style>
body {{ font-family: sans-serif; max-width: 1200px; margin: 1em auto; padding: 0 1em; }}
table {{ border-collapse: collapse; margin: 0.5em 0; font-size: 0.9em; }}
td, th {{ border: 1px solid #ccc; padding: 2px 6px; text-align: right; }}
img {{ max-width: 100%; }} .note {{ color: #a40; }}
</style></head><body>
<h1>shadebench report: {title}</h1>
{body}
</body></html>
"""


def build(run_dir: Path, out: Path, grid_scene: str | None) -> Report:
    summary = read_table(run_dir, "summary.csv")
    errors = read_table(run_dir, "errors.csv")
    try:
        meta: dict[str, Any] | None = read_meta(run_dir)
    except BadInput as exc:
        meta = None
        print(f"report: warning: {exc}", file=sys.stderr)
    out.mkdir(parents=True, exist_ok=True)
    rep = Report()
    image_dir = run_dir / "images"
    errors = add_flip(errors, image_dir)
    cells = cell_table(summary, errors)
    cost = cost_table(cells)
    ratios, ratio_detail = ratio_tables(summary)
    slopes: list[dict[str, Any]] = []
    orders: list[dict[str, Any]] = []
    chosen = primary_reference(errors)

    sec = rep.sections
    sec.append(("The cost of a target quality",
                "<p>Cheapest successful cell (by median frame time) whose RMSE against the "
                "scene's reference is at most the target. References: "
                + ", ".join(f"{html.escape(s)}: {html.escape(r)}" for s, r in chosen.items())
                + ".</p>" + table_html(cost, "cost")))
    speed = "".join(img_html(fig_speed_error(cells, s, out, rep), f"speed vs error, {s}")
                    for s in sorted(cells["scene"].unique()))
    sec.append(("Speed against error", "<p>One series per backend x interpolant, the points "
                "being mesh levels; circled points are the Pareto front (no other cell is "
                "both faster and more accurate). Runs with several thread counts show the "
                "largest.</p>" + speed))
    multi = [s for s, g in cells.groupby("scene") if g["triangles"].nunique() > 1]
    scal_figs = [fig_scaling(cells, s, out, rep, slopes) for s in sorted(cells["scene"].unique())]
    scal = "".join(img_html(f, f"scaling, {f}") for f in scal_figs if f)
    sec.append(("Scaling", "<p>Fitted slope of log time against log triangles (at the "
                "largest resolution) and log pixels (at the densest mesh).</p>"
                + scal + table_html(pd.DataFrame(slopes), "slopes")))
    conv_scenes = [s for s in multi if chosen.get(s) == "exact"]
    conv = "".join(img_html(fig_convergence(cells, s, out, rep, orders), f"convergence, {s}")
                   for s in conv_scenes)
    sec.append(("Convergence", "<p>RMSE against the exact (ray-cast) shading as the mesh "
                "is refined; order = minus the fitted log-log slope.</p>"
                + (conv or "<p><em>no scene with an exact reference and several "
                   "levels</em></p>") + table_html(pd.DataFrame(orders), "orders")))
    sec.append(("Ratios", "<p>Median-time ratios of cells measured in this same run that "
                "differ only in interpolant; per backend and resolution the geometric mean "
                "over scenes and levels (groups = how many).</p>"
                + table_html(ratios, "ratios")
                + "<details><summary>per cell group</summary>"
                + table_html(ratio_detail, "ratios-detail") + "</details>"))
    flip_rows = errors[errors["flip_mean"].notna()][
        ["backend", "interp", "scene", "mesh_level", "width", "height", "reference", "rmse",
         "flip_mean"]]
    sec.append(("Perceived error (FLIP)", "<p>Mean FLIP (NVIDIA's perceptual metric, "
                "<code>flip-evaluator</code>, LDR, 67 pixels per degree) of each saved 8-bit "
                "cell image against the saved reference image, over the whole image. The "
                "PNG values are taken as sRGB-encoded, i.e. as displayed, although shadebench "
                "writes linear shade (no gamma). Cells without saved images have none. It is "
                "also the second row of the speed/error figures.</p>"
                + table_html(flip_rows, "flip")))
    grid = fig_image_grid(errors, image_dir, out, rep, grid_scene)
    sec.append(("Images", img_html(grid, "image grid") if grid else "<p><em>no images"
                "</em></p>"))
    stab_path = find_stability(run_dir)
    if stab_path is not None:
        stab = read_stability(stab_path)
        sec.append(("Stability", f"<p>From {html.escape(str(stab_path.relative_to(run_dir)))}"
                    ".</p>" + img_html(fig_stability(stab, out, rep), "stability")))
    else:
        rep.notes.append("Stability: the run has no stability.csv.")
    failed = pd.concat([summary[summary["error"] != ""][CELL_COLS + ["error"]],
                        errors[errors["error"] != ""][CELL_COLS + ["error"]]]
                       ).drop_duplicates()
    sec.append(("Failed cells", table_html(failed, "failed")))
    sec.append(("Environment", environment_html(meta)))
    if rep.notes:
        sec.append(("Notes", "<ul>" + "".join(f'<li class="note">{html.escape(n)}</li>'
                                              for n in rep.notes) + "</ul>"))
    write_csvs(out, {"cost_of_quality": cost, "ratios": ratios, "ratios_detail": ratio_detail,
                     "scaling_slopes": pd.DataFrame(slopes),
                     "convergence_order": pd.DataFrame(orders), "flip": flip_rows,
                     "cells": cells, "failed_cells": failed})
    body = "".join(f"<h2>{html.escape(t)}</h2>\n{b}\n" for t, b in rep.sections)
    (out / "index.html").write_text(PAGE.format(title=html.escape(run_dir.name or
                                                              str(run_dir)), body=body))
    return rep


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description="Write DIR/report/index.html from a sweep.")
    ap.add_argument("dir", type=Path, help="a sweep output directory")
    ap.add_argument("--out", type=Path, help="output directory (default DIR/report)")
    ap.add_argument("--grid-scene", help="scene of the image grid (default: the one with "
                    "the most saved images)")
    args = ap.parse_args(argv)
    if not args.dir.is_dir():
        print(f"report: bad input: {args.dir}: not a directory", file=sys.stderr)
        return 2
    try:
        rep = build(args.dir, args.out or args.dir / "report", args.grid_scene)
    except BadInput as exc:
        print(f"report: bad input: {exc}", file=sys.stderr)
        return 2
    print(f"report: wrote {(args.out or args.dir / 'report') / 'index.html'} with "
          f"{len(rep.figures)} figures")
    for note in rep.notes:
        print(f"report: note: {note}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
