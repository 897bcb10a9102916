#Design sweeps : which robot variants pass these lines(the verdicts of `check` per variant, the
#geometry built once per input), sharded into resumable results files and merged.
pipeclimb_library(design SOURCES design.cpp DEPS core network pcf geometry robot kinematics
                      mechanics dynamics multibody verdicts records study)
