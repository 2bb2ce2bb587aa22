#include "elf_symbols.h"

#include <elf.h>

#include <cstring>
#include <fstream>
#include <vector>

namespace vgrasp::internal {
namespace {

// Files are read with bounds checked against the file size: a truncated or
// hostile header gives kNotElf, never a read outside the buffer.
constexpr size_t kMaxPluginFileBytes = size_t{1} << 30;

bool ReadAll(const std::string& path, std::vector<char>* bytes, std::string* why) {
  std::ifstream in(path, std::ios::binary | std::ios::ate);
  if (!in) return *why = "cannot read the file", false;
  const std::streamoff size = in.tellg();
  if (size < 0 || static_cast<size_t>(size) > kMaxPluginFileBytes) return *why = "file too large", false;
  bytes->resize(static_cast<size_t>(size));
  in.seekg(0);
  if (!in.read(bytes->data(), size)) return *why = "cannot read the file", false;
  return true;
}

template <class T>
bool At(const std::vector<char>& b, uint64_t offset, T* out) {
  if (offset > b.size() || b.size() - offset < sizeof(T)) return false;
  std::memcpy(out, b.data() + offset, sizeof(T));
  return true;
}

}  // namespace

ElfSymbolCheck ElfExportsSymbol(const std::string& path, const std::string& symbol, std::string* why) {
  std::string dummy;
  if (!why) why = &dummy;
  std::vector<char> b;
  if (!ReadAll(path, &b, why)) return ElfSymbolCheck::kNotElf;
  Elf64_Ehdr eh;
  if (!At(b, 0, &eh) || std::memcmp(eh.e_ident, ELFMAG, SELFMAG) != 0) {
    *why = "not an ELF file";
    return ElfSymbolCheck::kNotElf;
  }
  if (eh.e_ident[EI_CLASS] != ELFCLASS64 || eh.e_ident[EI_DATA] != ELFDATA2LSB) {
    *why = "not a 64-bit little-endian ELF file";
    return ElfSymbolCheck::kNotElf;
  }
  if (eh.e_type != ET_DYN) {
    *why = "not a shared library";
    return ElfSymbolCheck::kNotElf;
  }
  if (eh.e_shentsize != sizeof(Elf64_Shdr)) {
    *why = "unexpected section header size";
    return ElfSymbolCheck::kNotElf;
  }
  for (uint16_t i = 0; i < eh.e_shnum; ++i) {
    Elf64_Shdr sh;
    if (!At(b, eh.e_shoff + uint64_t{i} * sizeof(Elf64_Shdr), &sh)) break;
    if (sh.sh_type != SHT_DYNSYM || sh.sh_entsize != sizeof(Elf64_Sym)) continue;
    Elf64_Shdr strtab;
    if (sh.sh_link >= eh.e_shnum || !At(b, eh.e_shoff + uint64_t{sh.sh_link} * sizeof(Elf64_Shdr), &strtab))
      break;
    if (strtab.sh_offset > b.size() || b.size() - strtab.sh_offset < strtab.sh_size) break;
    const uint64_t count = sh.sh_size / sizeof(Elf64_Sym);
    for (uint64_t k = 0; k < count; ++k) {
      Elf64_Sym sym;
      if (!At(b, sh.sh_offset + k * sizeof(Elf64_Sym), &sym)) break;
      if (sym.st_shndx == SHN_UNDEF || sym.st_name >= strtab.sh_size) continue;
      const char* name = b.data() + strtab.sh_offset + sym.st_name;
      const size_t room = strtab.sh_size - sym.st_name;
      if (strnlen(name, room) == symbol.size() && std::memcmp(name, symbol.data(), symbol.size()) == 0)
        return ElfSymbolCheck::kExported;
    }
  }
  return ElfSymbolCheck::kMissing;
}

}  // namespace vgrasp::internal
