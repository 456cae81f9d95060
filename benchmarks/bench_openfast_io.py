"""Benchmark: writing an OpenFAST input set for a 600 s turbulent case (`ccatmd openfast write`:
field synthesized, written as .bts, read back for our loads, decks written) and reading a 600 s
OpenFAST output back into the common result (the shipped turbulent TMD case). Medians of 5;
goals: write under 10 s, read under 1 s.
Run:  python benchmarks/bench_openfast_io.py"""
import json
import statistics
import tempfile
import time
from pathlib import Path


def main():
    from openfast_model import read_channels, result_from_outputs, write_decks
    from openfast_model.reference import reference_data_dir
    from turbine import load_turbine
    from validation.openfast_cases import openfast_case
    from validation.runs import RunOptions
    tb = load_turbine()
    o = RunOptions(device="tmd", wind_m_s=12.0, ti=0.1, seed=1, pitch_deg=0.0, duration_s=600.0)
    write, read = [], []
    for _ in range(5):
        with tempfile.TemporaryDirectory() as tmp:
            t = time.perf_counter()
            case, _, _, deck = openfast_case(tb, o, Path(tmp), 30.0)
            write_decks(case, Path(tmp), deck)
            write.append(time.perf_counter() - t)
        t = time.perf_counter()
        result_from_outputs(read_channels(reference_data_dir() / "turbulent_tmd.outb"), True, 30.0)
        read.append(time.perf_counter() - t)
    print(json.dumps({"write_600s_turbulent_s": statistics.median(write), "read_600s_output_s": statistics.median(read)}))


if __name__ == "__main__":
    main()
