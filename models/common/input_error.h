// A user's mistake in something the run was given (scenario, ELF, image, option): the CLI reports
// the message and exits with code 2. The message names the file and, where known, the line.
#pragma once

#include <stdexcept>
#include <string>

namespace rvp {

class InputError : public std::runtime_error {
public:
    using std::runtime_error::runtime_error;
};

}  // namespace rvp
