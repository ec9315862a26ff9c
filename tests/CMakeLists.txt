# Test suite (GoogleTest under ctest).
