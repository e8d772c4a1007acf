// Expands RVP_REGS_FILE (a device's <device>_regs.def) into `enum Reg` of its register offsets.
// Include inside the device class after defining RVP_REGS_FILE.
enum Reg : std::uint32_t {
#define RVP_REG(DEV, NAME, OFFSET, RESET, ACCESS, DOC) NAME = OFFSET,
#define RVP_FIELD(DEV, REG, NAME, LSB, WIDTH, DOC)
#include RVP_REGS_FILE
#undef RVP_REG
#undef RVP_FIELD
};
