// Expands RVP_REGS_FILE (a device's <device>_regs.def) into RegisterSpec initialisers, one per
// register, for the brace list of a std::vector<RegisterSpec>.
#define RVP_REG(DEV, NAME, OFFSET, RESET, ACCESS, DOC) {#NAME, OFFSET, RESET, Access::ACCESS, DOC},
#define RVP_FIELD(DEV, REG, NAME, LSB, WIDTH, DOC)
#include RVP_REGS_FILE
#undef RVP_REG
#undef RVP_FIELD
