// Reads an ELF shared object's dynamic symbol table without loading it, so the
// plugin loader can tell a vgrasp plugin from any other library before dlopen
// runs the library's constructors.
#pragma once

#include <string>

namespace vgrasp::internal {

enum class ElfSymbolCheck { kExported, kMissing, kNotElf };

// Whether the 64-bit little-endian ELF file at `path` exports `symbol` (a defined
// entry of .dynsym). `why` says what was wrong for kNotElf.
ElfSymbolCheck ElfExportsSymbol(const std::string& path, const std::string& symbol, std::string* why);

}  // namespace vgrasp::internal
