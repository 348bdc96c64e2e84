"""Hand-made mutants of the gate (gate.py, gate_checks.py, gate_ab.py), sweep_tables.py and report_tables.py, each against the
new in-process test written for it (issue 18: every new test seen failing against a bug
it targets). Runs in a scratch copy of scripts/ and tests/scripts/ (the tree is never
changed): each mutant must make its test fail (exit 1), and the unmutated copy must pass.

    .venv/bin/python tests/mutate/hand_mutants.py      # about a minute
"""
import shutil, subprocess, sys
from pathlib import Path
import tempfile
WT = Path(__file__).resolve().parents[2]
HM = Path(tempfile.mkdtemp(prefix="hand-mutants-"))
G, S, R = "gate.py", "sweep_tables.py", "report_tables.py"
M = [
 (G, '"failed in baseline too", NOTE', '"failed in baseline too", FAIL', "test_gate_checks.py::test_check_cells_missing_new_failed_fixed_rows"),
 (G, "PASS if low <= cv <= limit else FAIL", "PASS if low < cv <= limit else FAIL", "test_gate_checks.py::test_accuracy_band_is_closed_on_both_sides"),
 (G, 'limit = max(bv * (1.0 + tol["rel"]), bv + tol["abs"])', 'limit = min(bv * (1.0 + tol["rel"]), bv + tol["abs"])', "test_gate_checks.py::test_accuracy_absolute_floor_widens_the_band_near_zero"),
 (G, '"in the mean" if judged', '"in mean" if judged', "test_gate_checks.py::test_ratio_rows_print_each_group_and_the_geomean"),
 (G, "PASS if gm <= limit else FAIL", "PASS if gm < limit else FAIL", "test_gate_checks.py::test_a_judged_ratio_fails_above_one_plus_max_increase"),
 (G, 'else "information", SKIP))', 'else "info", SKIP))', "test_gate_checks.py::test_ratio_with_no_group_over_min_ms_is_skipped"),
 (G, "bad = gm > limit and rel > rel_limit and pa < alpha", "bad = gm > limit or rel > rel_limit and pa < alpha", "test_gate_checks.py::test_absolute_needs_the_far_limit_the_relative_limit_and_significance"),
 (G, "bad = gm > limit and rel > rel_limit and pa < alpha", "bad = gm > limit and pa < alpha", "test_gate_checks.py::test_absolute_needs_the_far_limit_the_relative_limit_and_significance"),
 (G, "backend = str(med.idxmin())", "backend = str(med.idxmax())", "test_gate_checks.py::test_absolute_host_is_the_backend_that_moved_least"),
 (G, "rel = lr - h\n", "rel = lr\n", "test_gate_checks.py::test_absolute_a_slower_host_is_not_a_regression"),
 (G, "if len(lr) < min_cells:", "if len(lr) <= min_cells:", "test_gate_checks.py::test_absolute_unchanged_times_have_p_one_and_few_cells_skip"),
 (G, "running = max(running, min(1.0, (m - rank) * p[i]))", "running = max(running, min(1.0, (m - rank - 1) * p[i]))", "test_gate_checks.py::test_absolute_holm_over_groups"),
 (G, 'return False, "meta.json lacks host or cpu"', 'return False, "meta.json lacks host"', "test_gate_checks.py::test_absolute_skips_when_off_elsewhere_or_empty"),
 (G, '("min_rounds", 2, 1e6)', '("min_rounds", 1, 1e6)', "test_gate_cli.py::test_load_config_names_the_file_and_the_fault"),
 (G, 'or not 0 < instr["threshold"] < 1', 'or not 0 < instr["threshold"] <= 1', "test_gate_cli.py::test_load_config_names_the_file_and_the_fault"),
 (G, 'if absolute.get("enabled", True):', 'if True:', "test_gate_cli.py::test_load_config_accepts_the_bounds_and_a_disabled_absolute"),
 (G, 'and not c.name.endswith(" cell")]', ']', "test_gate_cli.py::test_summarize_ab_mode_inconclusive_and_not_compared"),
 (G, 'parts = [f"{counts[PASS]} pass", f"{counts[FAIL]} FAIL"]', 'parts = [f"{counts[PASS]} pass", f"{counts[FAIL]} fail"]', "test_gate_cli.py::test_summarize_committed_mode_counts_each_verdict"),
 (G, 'print("  ".join(c.ljust(w)', 'print(" ".join(c.ljust(w)', "test_gate_cli.py::test_print_checks_aligns_columns"),
 (G, "(args.baseline or args.current or args.no_absolute)", "(args.baseline or args.current)", "test_gate_cli.py::test_main_usage_errors_exit_2_with_argparse_message"),
 (G, 'print(f"gate: bad input: {args.config}: {type(exc).__name__}: {exc}", file=sys.stderr)', 'print(f"gate: bad input: {args.config}: {exc}", file=sys.stderr)', "test_gate_cli.py::test_main_config_of_the_wrong_shape_exits_2_naming_it"),
 (G, "shown = [c for c in checks if c.verdict == FAIL] if only_failures else checks", "shown = checks", "test_gate_cli.py::test_main_only_failures_prints_the_failing_rows"),
 (G, 'return "-" if x is None or', 'return "" if x is None or', "test_gate_checks.py::test_fmt_four_significant_digits_and_dash_for_missing"),
 (G, "u = (R - 1) / (1 - R / A)", "u = (R - 1) / (1 - R / A) * 1.01", "test_gate_ab_units.py::test_the_interval_edge_has_e_value_one_over_alpha"),
 (G, "if n < 2 or R >= A:", "if n < 2 or R > A * 2:", "test_gate_ab_units.py::test_half_width_tuned_elsewhere_and_too_few_rounds"),
 (G, "return 0.0 if mean == 0 else math.inf", "return 0.0", "test_gate_ab_units.py::test_e_value_without_spread_and_at_zero_mean"),
 (G, "return (-2 * math.log(alpha_tune) + math.log(-2 * math.log(alpha_tune) + 1)) / n_star", "return (-2 * math.log(alpha_tune) + math.log(-2 * math.log(alpha_tune))) / n_star", "test_gate_ab_units.py::test_tuning_is_howards_rule"),
 (G, "s = 1.4826 * float(np.median(np.abs(x - med)))", "s = 1.5 * float(np.median(np.abs(x - med)))", "test_gate_ab_units.py::test_winsorize_clips_to_k_mads"),
 (G, 'agg = "mean" if col == "instructions" else "min"', 'agg = "mean" if col == "instructions" else "mean"', "test_gate_ab_units.py::test_log_ratios_use_the_fastest_timed_frame_per_side"),
 (G, 'if (per <= 0).any().any():', 'if (per < 0).any().any():', "test_gate_ab_units.py::test_log_ratios_bad_input"),
 (G, "            per_round = per_round[complete]", "            per_round = per_round", "test_gate_ab_units.py::test_group_series_keep_only_complete_rounds"),
 (G, 'threshold = float(ab_cfg["cell_threshold" if name == "time cell" else "threshold"])', 'threshold = float(ab_cfg["threshold"])', "test_gate_ab_units.py::test_cells_are_judged_at_the_cell_threshold"),
 (G, '("cell_threshold", 1e-4, 10.0),', '', "test_gate_cli.py::test_load_config_names_the_file_and_the_fault"),
 (G, "elif ph < alpha_f and mean < -t:", "elif ph < alpha_f and mean < t:", "test_gate_ab_units.py::test_judge_family_minimum_detectable_effect"),
 (G, "mde = math.exp(hw_b + 0.8416 * sd / math.sqrt(n)) - 1", "mde = math.exp(hw_b + 0.8416 * sd / n) - 1", "test_gate_ab_units.py::test_judge_family_minimum_detectable_effect"),
 (G, '+ ("" if counts_for_exit else ", cell: not in the exit code"))', '+ ("" if counts_for_exit else ", cell"))', "test_gate_ab_units.py::test_judge_family_skip_and_inconclusive"),
 (G, "return FAIL if r > 1 + thr else IMPROVEMENT if r < 1 / (1 + thr) else PASS", "return FAIL if r > 1 + thr else IMPROVEMENT if r < 1 - thr else PASS", "test_gate_ab_units.py::test_instruction_threshold_edges"),
 (G, 'f"spread {100 * sp:.3f}% of a side\'s frames"', 'f"spread {sp:.3f}% of a side\'s frames"', "test_gate_ab_units.py::test_instruction_checks_are_geometric_means_with_their_spread"),
 (G, 'if per.empty or set(per.columns.get_level_values("side")) != set(SIDES):', 'if per.empty:', "test_gate_ab_units.py::test_instruction_bad_input"),
 (G, 'elif "unknown" in fb[k]:', 'elif "unknown" not in fb[k]:', "test_gate_ab_units.py::test_ab_cells_failed_fixed_and_not_compared"),
 (G, 'e["device"] = ""  # a side may name its Vulkan device apart', 'pass', "test_gate_ab_units.py::test_ab_accuracy_folds_the_passing_rows"),
 (G, '    if ab.measure == "instructions":\n        return checks + check_ab_instructions(ab, ab_cfg)', '    if ab.measure == "instructionz":\n        return checks + check_ab_instructions(ab, ab_cfg)', "test_gate_ab_units.py::test_main_ab_instructions_and_pass"),
 (G, "elif ab and open_checks:", "elif open_checks:", "test_gate_cli.py::test_summarize_committed_mode_counts_each_verdict"),
 (S, 'raise BadInput(f"{path}: line {text[:text.index(chr(0))].count(chr(10)) + 1} holds', 'raise BadInput(f"{path}: line {text[:text.index(chr(0))].count(chr(10))} holds', "test_sweep_tables_messages.py::test_read_bytes_and_text_faults"),
 (S, 'if len(row) != len(header):', 'if len(row) > len(header):', "test_sweep_tables_messages.py::test_read_csv_strict_faults"),
 (S, "va > vb * (1 + 1e-5) + 1e-12", "va > vb", "test_sweep_tables_messages.py::test_read_table_accepts_the_edges"),
 (S, "if not value.lstrip(\"-\").isdigit() or not value.isascii():", "if not value.lstrip(\"-\").isdigit():", "test_sweep_tables_messages.py::test_read_table_names_line_column_value_and_rule"),
 (S, 'if v < lo or (open_lo and v == lo) or (v > hi and not math.isinf(v)):', 'if v < lo or (v > hi and not math.isinf(v)):', "test_sweep_tables_messages.py::test_read_table_names_line_column_value_and_rule"),
 (S, '_check_ranges(path, df[ok], name)', '_check_ranges(path, df, name)', "test_sweep_tables_messages.py::test_a_failed_row_is_not_range_checked_and_cells_stay_strings"),
 (S, 'raise BadInput(f"{path}: missing columns: {\', \'.join(missing)}")', 'raise BadInput(f"{path}: missing columns: {missing[0]}")', "test_sweep_tables_messages.py::test_read_table_columns"),
 (S, 'bad = df.index[~df["side"].isin(SIDES)]', 'bad = df.index[~df["side"].isin(SIDES + ("left",))]', "test_sweep_tables_messages.py::test_a_comparison_table_checks_the_side"),
 (S, 'raise BadInput(f"{run_dir}: not a directory (it does not exist)")', 'raise BadInput(f"{run_dir}: not a directory")', "test_sweep_tables_messages.py::test_load_run_faults_and_options"),
 (S, 'f"{cell_label(df.loc[dup[0]], key)}")', 'f"{cell_label(df.loc[dup[0]])}")', "test_sweep_tables_messages.py::test_duplicate_row_names_its_line_and_cell"),
 (S, 'if major == 1 else \\', 'if major == 2 else \\', "test_sweep_tables_messages.py::test_read_npy_version_2_header"),
 (S, 'if len(body) != 4 * count:', 'if len(body) < 4 * count:', "test_sweep_tables_messages.py::test_read_npy"),
 (S, 'return np.asarray(im.convert("L"), dtype=np.float32) / 255.0', 'return np.asarray(im.convert("L"), dtype=np.float32) / 256.0', "test_sweep_tables_messages.py::test_read_png_gray"),
 (S, '    if timings.empty:\n        raise', '    if False:\n        raise', "test_sweep_tables_messages.py::test_load_comparison_faults"),
 (S, 'if row["backend"] not in ("soft", "lavapipe"):', 'if row["backend"] not in ("soft",):', "test_gate_checks.py::test_cell_label_names_level_device_and_reference"),
 (R, 'sort_values(["backend", "_px", "threads"])', 'sort_values(["backend", "resolution", "threads"])', "test_report_tables_fixture.py::test_ratio_tables_of_the_fixture"),
 (R, "if not (bias < BIAS_SHARE * target):", "if not (bias <= BIAS_SHARE * target):", "test_report_tables_fixture.py::test_judged_by_the_dense_bias_bound"),
 (R, 'meets = g[g["rmse"] <= target].sort_values(["ms_median", "triangles"])', 'meets = g[g["rmse"] <= target].sort_values(["triangles", "ms_median"])', "test_report_tables_fixture.py::test_cost_table_of_the_fixture"),
 (R, 'res = HEADLINE_RESOLUTION if (g["resolution"] == HEADLINE_RESOLUTION).any()', 'res = HEADLINE_RESOLUTION if False', "test_report_tables_fixture.py::test_headline_prefers_1024_and_the_most_threads"),
 (R, 'row[f"{interp}/phong"] = by.loc[interp, "ms_median"] / by.loc["phong",', 'row[f"{interp}/phong"] = by.loc["phong", "ms_median"] / by.loc[interp,', "test_report_tables_fixture.py::test_headline_table_of_the_fixture"),
 (R, 'row[f"judges <= {label}"] = "yes" if not judged(', 'row[f"judges <= {label}"] = "yes" if judged(', "test_report_tables_fixture.py::test_bias_and_implementation_tables_of_the_fixture"),
 (R, 'return df[t == t.max()]', 'return df[t == t.min()]', "test_report_tables_fixture.py::test_with_ref_columns_and_helpers"),
 (R, '        out["ref_level"] = ""', '        out["ref_level"] = "-"', "test_report_tables_fixture.py::test_with_ref_columns_and_helpers"),
 (R, 'for c in need[2:]:', 'for c in need[3:]:', "test_report_tables_fixture.py::test_stability_table"),
 (R, 'for p in (run_dir / "stability.csv", run_dir / "stability" / "stability.csv"):', 'for p in (run_dir / "stability" / "stability.csv", run_dir / "stability.csv"):', "test_report_tables_fixture.py::test_stability_table"),
 (R, 'df.to_csv(out / f"{name}.csv", index=False)', 'df.to_csv(out / f"{name}.csv")', "test_report_tables_fixture.py::test_write_csvs"),
 (R, '                detail[f"{num}/{den}"] = med[num] / med[den]', '                detail[f"{den}/{num}"] = med[num] / med[den]', "test_report_tables_fixture.py::test_ratio_tables_order_of_contenders_and_empty"),
 (R, 'return f"L{level}" if level else "Lnone"', 'return f"L{level}"', "test_report_tables_fixture.py::test_names_of_images_and_references"),
 (R, 'prim = errors[errors["reference"] == errors["scene"].map(chosen)]', 'prim = errors', "test_report_tables_fixture.py::test_cell_table_rows_order_and_reference"),
 (R, '    d = errors[(errors["reference"] == "dense") & errors["ref_bias_rmse"].notna()]', '    d = errors[(errors["reference"] == "dense") | errors["ref_bias_rmse"].notna()]', "test_report_tables_fixture.py::test_bias_table_rows_order_and_first_row"),
 (R, '    out["_px"] = out["resolution"].map(lambda r: int(r.split("x")[0]) * int(r.split("x")[1]))', '    out["_px"] = out["resolution"].map(lambda r: int(r.split("x")[0]) / int(r.split("x")[1]))', "test_report_tables_fixture.py::test_bias_table_rows_order_and_first_row"),
 (R, '        r = g.iloc[0]', '        r = g.iloc[-1]', "test_report_tables_fixture.py::test_bias_table_rows_order_and_first_row"),
 (R, 'meets = g[g["rmse"] <= target]', 'meets = g[g["rmse"] < target]', "test_report_tables_fixture.py::test_cost_table_none_meets_and_only_surface_references"),
 (R, 'if "reference" in cells else cells', 'if "reference" not in cells else cells', "test_report_tables_fixture.py::test_cost_table_none_meets_and_only_surface_references"),
 (R, 'out[col] = pd.to_numeric(out[col].replace("", np.nan), errors="coerce")', 'out[col] = pd.to_numeric(out[col].replace("", np.nan))', "test_report_tables_fixture.py::test_with_ref_columns_and_helpers"),
 (R, 'cells["pixels"] = cells["width"].astype(int) * cells["height"].astype(int)', 'cells["pixels"] = cells["width"].astype(float) * cells["height"].astype(int)', "test_report_tables_fixture.py::test_cell_table_rows_order_and_reference"),
 (S, 'errors = read_table(run_dir, "errors.csv", ab=True)', 'errors = read_table(run_dir, "errors.csv", ab=False)', "test_sweep_tables_messages.py::test_load_comparison_duplicates_and_sides"),
 (S, 'check_unique(pairs, [c for c in CELL_COLS if c != "device"] + ["round"], run_dir / "pairs.csv")', 'check_unique(pairs, CELL_COLS + ["round"], run_dir / "pairs.csv")', "test_sweep_tables_messages.py::test_load_comparison_duplicates_and_sides"),
 (S, 'return Comparison(run_dir, timings, errors, pairs, meta)', 'return Comparison(run_dir, timings, errors, timings, meta)', "test_sweep_tables_messages.py::test_load_comparison_reads_every_table"),
 (S, 'or len(data) < 10:', 'or len(data) <= 10:', "test_sweep_tables_messages.py::test_read_npy_ten_bytes_and_png_of_colour"),
 (S, 'dtype=np.float32) / 255.0', 'dtype=None) / 255.0', "test_sweep_tables_messages.py::test_read_npy_ten_bytes_and_png_of_colour"),
 (G, "elif be and not ce:", "elif be or not ce:", "test_gate_checks.py::test_check_cells_says_nothing_of_cells_fine_on_both_sides"),
 (G, "continue  # e.g. the angle columns of gouraud", "break", "test_gate_checks.py::test_accuracy_goes_on_to_the_next_metric_after_an_empty_one"),
 (G, "judged = db[k] >= min_ms", "judged = db[k] > min_ms", "test_gate_checks.py::test_ratio_defaults_and_the_min_ms_edge"),
 (G, 'stat: str = "ms_min") -> dict[tuple, float]:', 'stat: str = "ms_median") -> dict[tuple, float]:', "test_gate_checks.py::test_ratio_defaults_and_the_min_ms_edge"),
 (G, 'raise BadInput(f"gate config: absolute.correction {method!r} is not holm or bh")', 'raise BadInput(f"gate config: {method!r}")', "test_gate_checks.py::test_unknown_correction_message"),
 (G, 'if forced_off or not cfg.get("enabled", True):', 'if forced_off or not cfg.get("enabled", False):', "test_gate_checks.py::test_absolute_defaults_and_the_device_left_out_of_the_key"),
 (G, '    key = [c for c in CELL_COLS if c != "device"]\n    ok_b', '    key = list(CELL_COLS)\n    ok_b', "test_gate_checks.py::test_absolute_defaults_and_the_device_left_out_of_the_key"),
 (G, '+ check_accuracy(base, cur, cfg.get("accuracy", {}))', '+ check_accuracy(base, cur, cfg.get("accuracy"))', "test_gate_cli.py::test_main_with_a_config_of_only_the_ab_tables"),
 (G, 'help="print only FAIL rows")', 'help="print only FAILs")', "test_gate_cli.py::test_main_help_names_the_modes_and_options"),
 (G, "if n < 2 or R >= A:", "if n < 3 or R >= A:", "test_gate_ab_units.py::test_half_width_of_two_rounds_can_be_finite_and_three_values_are_winsorized"),
 (G, "    if len(x) < 3:", "    if len(x) < 4:", "test_gate_ab_units.py::test_half_width_of_two_rounds_can_be_finite_and_three_values_are_winsorized"),
 (G, "if (per <= 0).any().any():", "if (per <= 0.5).any().any():", "test_gate_ab_units.py::test_log_ratios_of_sub_millisecond_frames"),
 (G, 'judge_family("time backend", family_series(pairs, ["backend"], k), ab_cfg, True)', 'judge_family("time backend", family_series(pairs, ["backend"], k), ab_cfg, False)', "test_gate_ab_units.py::test_only_cell_checks_say_they_are_not_in_the_exit_code"),
 (G, 'subject = cell_label(dict(zip(key, k), device=""), CELL_COLS + (', 'subject = cell_label(dict(zip(key, k), device="?"), CELL_COLS + (', "test_gate_ab_units.py::test_ab_cells_of_a_vulkan_device_and_the_ab_mode_without_accuracy"),
 (G, 'check_ab_accuracy(ab, cfg.get("accuracy", {}))', 'check_ab_accuracy(ab, cfg.get("accuracy"))', "test_gate_ab_units.py::test_ab_cells_of_a_vulkan_device_and_the_ab_mode_without_accuracy"),
]
def fresh():
    shutil.rmtree(HM, ignore_errors=True)
    shutil.copytree(WT / "scripts", HM / "scripts")
    shutil.copytree(WT / "tests" / "scripts", HM / "tests" / "scripts", ignore=shutil.ignore_patterns("__pycache__"))
fresh()
bad = 0
# G stands for the gate, which is three files since the split (gate.py's CLI, gate_checks.py,
# gate_ab.py): a gate mutant goes to the one of them that holds its pattern.
GATE_FILES = ("gate.py", "gate_checks.py", "gate_ab.py")
for f, pat, rep, test in M:
    if f == G:
        f = next((g for g in GATE_FILES if (HM / "scripts" / g).read_text().count(pat) == 1), G)
    p = HM / "scripts" / f
    orig = p.read_text()
    n = orig.count(pat)
    if n != 1:
        print(f"PATTERN x{n}: {f}: {pat[:60]}"); bad += 1; continue
    p.write_text(orig.replace(pat, rep))
    r = subprocess.run([str(WT / ".venv/bin/python"), "-m", "pytest", "-q", "-x", "-p", "no:cacheprovider",
                        f"tests/scripts/{test}"], cwd=HM, capture_output=True, text=True, timeout=600,
                       env={"PYTHONDONTWRITEBYTECODE": "1", "PATH": "/usr/bin:/bin"})
    p.write_text(orig)
    ok = r.returncode == 1
    bad += not ok
    print(("killed  " if ok else f"SURVIVED(rc {r.returncode})") + f" {test} <- {f}: {pat[:50]!r} -> {rep[:50]!r}")
    sys.stdout.flush()
# the unmutated copy passes
r = subprocess.run([str(WT / ".venv/bin/python"), "-m", "pytest", "-q", "-p", "no:cacheprovider"] +
                   sorted({f"tests/scripts/{t.split('::')[0]}" for *_, t in M}), cwd=HM, capture_output=True, text=True)
print("unmutated:", r.stdout.strip().splitlines()[-1])
print("not killed:", bad)
shutil.rmtree(HM, ignore_errors=True)
sys.exit(1 if bad or r.returncode else 0)
