#include "elf_symbols.h"

#include <elf.h>

#include <cstring>
#include <fstream>
#include <vector>

namespace vgrasp::internal {
namespace {

// Reads only what the check needs (the header, the section headers, .dynsym and
// its string table), each range checked against the file's size: a truncated or
// hostile header gives kNotElf/kMissing, never a read outside the file. Plugins
// are megabytes; this runs for each of them at every start.
class ElfFile {
 public:
  explicit ElfFile(const std::string& path) : in_(path, std::ios::binary | std::ios::ate) {
    if (in_) size_ = static_cast<uint64_t>(in_.tellg());
  }
  bool ok() const { return static_cast<bool>(in_); }
  template <class T>
  bool Read(uint64_t offset, T* out) {
    return ReadBytes(offset, sizeof(T), reinterpret_cast<char*>(out));
  }
  bool Fits(uint64_t offset, uint64_t n) const { return offset <= size_ && size_ - offset >= n; }
  bool ReadBytes(uint64_t offset, uint64_t n, char* out) {
    if (!Fits(offset, n)) return false;
    in_.seekg(static_cast<std::streamoff>(offset));
    return static_cast<bool>(in_.read(out, static_cast<std::streamsize>(n)));
  }

 private:
  std::ifstream in_;
  uint64_t size_ = 0;
};

}  // namespace

ElfSymbolCheck ElfExportsSymbol(const std::string& path, const std::string& symbol, std::string* why) {
  std::string dummy;
  if (!why) why = &dummy;
  ElfFile f(path);
  if (!f.ok()) {
    *why = "cannot read the file";
    return ElfSymbolCheck::kNotElf;
  }
  Elf64_Ehdr eh;
  if (!f.Read(0, &eh) || std::memcmp(eh.e_ident, ELFMAG, SELFMAG) != 0) {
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
    if (!f.Read(eh.e_shoff + uint64_t{i} * sizeof(Elf64_Shdr), &sh)) break;
    if (sh.sh_type != SHT_DYNSYM || sh.sh_entsize != sizeof(Elf64_Sym)) continue;
    Elf64_Shdr strtab;
    if (sh.sh_link >= eh.e_shnum || !f.Read(eh.e_shoff + uint64_t{sh.sh_link} * sizeof(Elf64_Shdr), &strtab))
      break;
    // Sizes come from the file: check them before allocating anything.
    if (!f.Fits(strtab.sh_offset, strtab.sh_size) || !f.Fits(sh.sh_offset, sh.sh_size)) break;
    std::vector<char> names(strtab.sh_size);
    std::vector<Elf64_Sym> syms(sh.sh_size / sizeof(Elf64_Sym));
    if (!f.ReadBytes(strtab.sh_offset, strtab.sh_size, names.data()) ||
        !f.ReadBytes(sh.sh_offset, syms.size() * sizeof(Elf64_Sym), reinterpret_cast<char*>(syms.data())))
      break;
    for (const Elf64_Sym& sym : syms) {
      if (sym.st_shndx == SHN_UNDEF || sym.st_name >= names.size()) continue;
      const char* name = names.data() + sym.st_name;
      const size_t room = names.size() - sym.st_name;
      if (strnlen(name, room) == symbol.size() && std::memcmp(name, symbol.data(), symbol.size()) == 0)
        return ElfSymbolCheck::kExported;
    }
  }
  return ElfSymbolCheck::kMissing;
}

}  // namespace vgrasp::internal
