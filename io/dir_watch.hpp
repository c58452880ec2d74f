// SPDX-License-Identifier: MIT
/// @file
/// @brief "Something changed in these directories", from inotify: what the
///        hot-plug watcher (`director ports --watch`) and a link waiting for
///        its adapter to come back (io/reopening_host_end.hpp) wait on.
///
/// The kernel (devtmpfs) makes /dev/ttyUSB0 once the adapter's driver has
/// bound and removes it when the adapter goes; udev then makes and removes
/// /dev/serial/by-id/... and sets the node's group. Each of those is an
/// inotify event on its directory. A directory that does not exist yet
/// (/dev/serial/by-id before the first adapter of a boot, or after the last
/// one went) is watched through its nearest existing ancestor and watched
/// itself once it is made. Changes are coalesced: `onChange` runs once the
/// directories have been quiet for `settle`, in a task of the runner.
#pragma once

#include <filesystem>
#include <functional>
#include <memory>
#include <vector>

#include "core/status.hpp"
#include "io/runner.hpp"

namespace director::io {

class DirectoryWatch {
 public:
  DirectoryWatch(RealtimeRunner& runner, std::vector<std::filesystem::path> directories,
                 Duration settle, std::function<void()> onChange);
  ~DirectoryWatch();
  DirectoryWatch(const DirectoryWatch&) = delete;
  DirectoryWatch& operator=(const DirectoryWatch&) = delete;

  /// Starts watching (inotify_init1 and the watches); an error only when
  /// inotify is refused or no directory nor any ancestor can be watched.
  Status start();

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace director::io
