"""A stand-in for ParaView's Python package (tests/app/paraview_script_test.cpp): enough of
paraview.simple for scripts/paraview_open.py to run under plain python3 and record what it asked
ParaView to do."""
