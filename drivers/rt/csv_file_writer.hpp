// CsvFileWriter<Record>: a CSV file written from a cyclic loop without
// blocking it. write() only queues the record (BackgroundWriter); the
// writer thread formats it (`format`, the line without its newline) and
// writes it. close() says whether the file is complete: rows lost to a full
// queue or a failed write throw, naming the file.
#pragma once

#include <cerrno>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <functional>
#include <memory>
#include <stdexcept>
#include <string>

#include "drivers/rt/background_writer.hpp"

namespace hil::rt {

template <typename Record>
class CsvFileWriter {
 public:
  using Format = std::function<std::string(const Record&)>;

  /// Creates `path` and writes `header` (without its newline). Throws
  /// hil::Error (Errc::kIo) naming the path if it cannot be created.
  CsvFileWriter(const std::string& path, const std::string& header, Format format, std::size_t queue_rows)
      : path_(path), format_(std::move(format)) {
    file_ = std::fopen(path.c_str(), "w");
    if (!file_) throw Error(Errc::kIo, "cannot write " + path + ": " + std::strerror(errno));
    std::setvbuf(file_, nullptr, _IOFBF, 1 << 16);
    put(header);
    writer_ = std::make_unique<BackgroundWriter<Record>>(
        queue_rows, [this](const Record& r) { put(format_(r)); },
        [this] {
          if (std::fflush(file_) != 0) fail(errno);
        });
  }
  ~CsvFileWriter() {
    try {
      close();
    } catch (...) {  // kept: a destructor must not throw (no send here)
      // close() is called explicitly where the error can be reported.
    }
  }
  CsvFileWriter(const CsvFileWriter&) = delete;
  CsvFileWriter& operator=(const CsvFileWriter&) = delete;

  /// Queues one row. Cycle-safe: no allocation, no I/O, never blocks.
  void write(const Record& r) noexcept {
    ++rows_;
    writer_->push(r);
  }

  /// Writes what is queued and closes the file. Throws hil::Error (Errc::kIo)
  /// naming the path if a row was lost or a write failed. Idempotent.
  void close() {
    if (!file_) return;
    writer_->finish();
    const std::uint64_t lost = writer_->dropped();
    if (std::fclose(file_) != 0) fail(errno);
    file_ = nullptr;
    if (lost > 0)
      throw Error(Errc::kIo, path_ + ": " + std::to_string(lost) + " of " + std::to_string(rows_) +
                               " rows lost (the writer fell " + std::to_string(writer_->capacity()) +
                               " rows behind: is the file on slow or network storage?)");
    if (write_errno_ != 0) throw Error(Errc::kIo, path_ + ": write failed (" + std::strerror(write_errno_) + ")");
  }

  const std::string& path() const noexcept { return path_; }

 private:
  void put(const std::string& line) {
    if (std::fputs(line.c_str(), file_) == EOF || std::fputc('\n', file_) == EOF) fail(errno);
  }
  void fail(int e) noexcept {
    if (write_errno_ == 0) write_errno_ = e != 0 ? e : EIO;
  }

  std::string path_;
  Format format_;
  std::FILE* file_ = nullptr;
  std::uint64_t rows_ = 0;  // rows queued or lost (the cycle's thread)
  int write_errno_ = 0;     // the writer thread's first error; read after finish()
  std::unique_ptr<BackgroundWriter<Record>> writer_;
};

}  // namespace hil::rt
