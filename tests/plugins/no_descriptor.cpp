// A shared library that is not an alight plugin.
extern "C" __attribute__((visibility("default"))) int some_function() { return 42; }
