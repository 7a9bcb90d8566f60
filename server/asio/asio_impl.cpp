// The one translation unit that compiles Asio's and Beast's implementation
// (separate-compilation mode): every other file sees only their declarations.
#include <boost/asio/impl/src.hpp>
#include <boost/beast/src.hpp>
