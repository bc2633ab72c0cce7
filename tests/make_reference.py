"""Regenerate the stored reference series (only when a model change is intended).

    python tests/make_reference.py          # tests/data/reference_default.csv: the default run every 10 s
    python tests/make_reference.py tight    # tests/data/reference_tight.csv.gz: the default mission solved
                                            # by scipy's Radau (an independent method) at rtol = atol = 1e-8

The tight reference starts from the settle phase run at 1e-8 too, so the accuracy test measures every
error a default-tolerance run makes.
"""
import json
import sys
import time
from pathlib import Path

import ttt_cli

DATA = Path(__file__).parent / "data"
CHANNELS = ["altitude_m", "thrust_N", "fuel_mass_kg", "engine_spool_speed_pct", "bleed_pressure_Pa",
            "lca_supply_temp_K", "ipp_speed_rad_per_s", "ipp_valve_position", "ftms_bypass_valve_position",
            "fuel_tank_temp_K", "fuel_to_engine_temp_K", "engine_oil_temp_K", "cockpit_temp_K", "pao_temp_K"]
TIGHT = 1e-8
TIGHT_CHANNELS = ["fuel_mass_kg", "lca_supply_temp_K", "fuel_tank_temp_K", "fuel_to_engine_temp_K",
                  "engine_oil_temp_K", "cockpit_temp_K", "pao_temp_K", "ipp_speed_rad_per_s"]


def tight_reference() -> None:
    import numpy as np
    import scipy
    from scipy.integrate import solve_ivp
    params = ttt_cli.load_params().with_overrides({"general.rtol": TIGHT, "general.atol_scale": TIGHT})
    p = ttt_cli.ode_problem(params)
    t0 = time.perf_counter()
    sol = solve_ivp(p.fun, p.t_span, p.y0, method="Radau", jac=p.jac, vectorized=True, rtol=TIGHT, atol=p.atol,
                    t_eval=p.t_eval)
    wall = time.perf_counter() - t0
    assert sol.success, sol.message
    ts = p.result(sol.t, sol.y).timeseries
    out = DATA / "reference_tight.csv.gz"
    ts[["time_s"] + TIGHT_CHANNELS].to_csv(out, index=False, float_format="%.10g")
    meta = {"method": "scipy.integrate.solve_ivp Radau", "scipy": scipy.__version__, "ttt": ttt_cli.__version__,
            "rtol": TIGHT, "atol_scale": TIGHT, "params_sha256": ttt_cli.load_params().digest(),
            "n_rhs_evals": int(sol.nfev), "n_jac_evals": int(sol.njev), "wall_time_s": round(wall, 2),
            "rows": int(np.size(sol.t))}
    (DATA / "reference_tight.json").write_text(json.dumps(meta, indent=2) + "\n")
    print(f"wrote {out} ({meta['rows']} rows, {wall:.1f} s)")


if __name__ == "__main__":
    if sys.argv[1:] == ["tight"]:
        tight_reference()
    else:
        ts = ttt_cli.simulate(ttt_cli.load_params()).timeseries
        out = DATA / "reference_default.csv"
        ts.loc[ts.time_s % 10 == 0, ["time_s"] + CHANNELS].to_csv(out, index=False, float_format="%.6f")
        print(f"wrote {out}")
