// contactcal::Error and InputError: the only exceptions the libraries throw.
//
// Error      - the work failed (a simulation blew up, a fit did not converge): `calibrate` exits 1.
// InputError - the user's input is wrong (a file, a parameter, an option): `calibrate` exits 2.
// The message is complete on its own: it names the file or parameter, what was expected and what
// was found, so that cli/ only has to print it.
#pragma once

#include <stdexcept>
#include <string>

namespace contactcal {

class Error : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

class InputError : public Error {
 public:
  using Error::Error;
};

}  // namespace contactcal
