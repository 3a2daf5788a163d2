# Small programs showing the C++ API.
