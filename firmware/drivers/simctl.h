/* Simulation-control device (models/simctl/simctl_regs.def): ends the run, prints without UART
 * timing, records numbered or named phase markers, reads simulated time. Exists only in the VP, not on the board. */
#ifndef RVP_SIMCTL_H
#define RVP_SIMCTL_H

#include <stdint.h>

__attribute__((noreturn)) void rvp_simctl_exit(int code);
void rvp_simctl_putchar(char c);
void rvp_simctl_mark(uint32_t phase); /* the VP records (phase, simulated time) */
/* Starts the phase `name` (NUL-terminated, at most 63 characters, in RAM for the whole run: the VP
 * reads it at the write) and ends the one before; NULL only ends it. */
void rvp_simctl_phase(const char* name);
uint64_t rvp_simctl_time_ns(void); /* simulated time in nanoseconds */

#endif
