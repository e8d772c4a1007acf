// libsystemc.so's main() calls sc_main, so a program linking SystemC must define it. A harness's
// main is libFuzzer's, which never calls SystemC's main: this one only satisfies the linker.
extern "C" int sc_main(int, char**) { return 1; }
