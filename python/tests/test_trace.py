"""A calibration's trace.csv into NumPy arrays (the C++ reader; its round trip with
write_trace_csv is tested in tests/calibrate/trace_io_test.cpp)."""
import math

import numpy as np
import pytest

import creepdem

TRACE = ('index,stage,specimen_seed,from_cache,feasible,cohesion_Pa,effective_modulus_Pa,peak_stress_Pa,'
         'youngs_modulus_Pa,misfit,note\n'
         '0,noise,1,0,1,49480000,34150000000,36012345.5,37000000000,0.0123,\n'
         '1,"staged:cohesion",2,1,1,45000000,34150000000,33000000,36900000000,0.5,"a note, with comma\nand line"\n'
         '2,ceres,1,0,0,50000000,34150000000,,,,collapsed\n')


def test_trace_columns(tmp_path):
    p = tmp_path / "trace.csv"
    p.write_text(TRACE)
    t = creepdem.read_trace(p)
    assert t["stage"] == ["noise", "staged:cohesion", "ceres"]
    assert t["note"] == ["", "a note, with comma\nand line", "collapsed"]
    np.testing.assert_array_equal(t["index"], [0, 1, 2])
    np.testing.assert_array_equal(t["cohesion_Pa"], [49.48e6, 45e6, 50e6])
    assert t["peak_stress_Pa"][0] == 36012345.5
    assert math.isnan(t["misfit"][2]) and math.isnan(t["youngs_modulus_Pa"][2])
    assert t["feasible"].dtype == np.float64


def test_trace_errors_name_line(tmp_path):
    p = tmp_path / "trace.csv"
    p.write_text(TRACE.replace("0,noise,1,0,1,", "0,noise,1,0,x,"))
    with pytest.raises(RuntimeError, match=r"trace.csv:2: column 'feasible' = 'x' is not a number"):
        creepdem.read_trace(p)
    p.write_text(TRACE + "3,ceres,1\n")  # line 6: the note of row 1 spans lines 3-4
    with pytest.raises(RuntimeError, match=r"trace.csv:6: 3 fields, the header has 11"):
        creepdem.read_trace(p)
