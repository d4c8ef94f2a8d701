// SPDX-License-Identifier: MIT
#include "quadcert/report/atomic_file.h"

#include <fstream>
#include <stdexcept>

#include "quadcert/core/interrupt.h"
#include "quadcert/report/output_folder.h"

namespace qc {

void write_file_atomic(const std::filesystem::path& path, const std::string& content) {
  namespace fs = std::filesystem;
  throw_if_interrupted();
  if (path.has_parent_path()) fs::create_directories(path.parent_path());
  TemporaryFile tmp(path);  // removed by its destructor unless committed
  {
    std::ofstream out(tmp.path(), std::ios::binary | std::ios::trunc);
    if (!out) throw std::runtime_error("cannot open " + tmp.path().string() + " for writing");
    out.write(content.data(), static_cast<std::streamsize>(content.size()));
    out.flush();
    if (!out) throw std::runtime_error("cannot write " + tmp.path().string());
  }
  throw_if_interrupted();
  tmp.commit();
  note_output_file(path);
}

}  // namespace qc
