// The translation unit that compiles the module tests' precompiled header (tests/CMakeLists.txt).
