#include "harmonic.hpp"
#include <dec/error.hpp>
namespace dec::cli::harmonic {
int run_hodge(const Options&) { throw InputError("hodge: not yet"); }
}
