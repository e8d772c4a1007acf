// Expands RVP_REGS_FILE (a device's <device>_regs.def) into `enum Field` of its field masks, named
// <REG>_<FIELD> (e.g. STATUS_DONE). Include in the device's .cpp after defining RVP_REGS_FILE.
enum Field : std::uint32_t {
#define RVP_REG(DEV, NAME, OFFSET, RESET, ACCESS, DOC)
#define RVP_FIELD(DEV, REG, NAME, LSB, WIDTH, DOC) REG##_##NAME = ((1u << (WIDTH)) - 1) << (LSB),
#include RVP_REGS_FILE
#undef RVP_REG
#undef RVP_FIELD
};
