#pragma once
// The MPI adapter of Communicator: compositing strategies run across processes unchanged. Contract:
// one thread (the one that constructed MpiSession) calls MPI; a rank's sends are nonblocking and
// their buffers are held until MPI reports them done, so the "send first, then receive" pattern of
// the strategies cannot deadlock on large messages. Messages from one rank to another are
// non-overtaking (same communicator and tag), as Communicator promises. A message is at most 2^31 - 1
// bytes (an RGBA32F image of 11585 x 11585).
#include <memory>
#include <string>
#include <vector>

#include "strata/composite/communicator.hpp"

namespace strata {

// MPI_Init on construction, MPI_Finalize on destruction; one per process.
class MpiSession {
 public:
  MpiSession(int* argc, char*** argv);
  ~MpiSession();
  MpiSession(const MpiSession&) = delete;
  MpiSession& operator=(const MpiSession&) = delete;
  // Ends every rank with `code` (MPI_Abort): what a rank does on an error the others cannot see.
  [[noreturn]] static void abort(int code);
};

class MpiCommunicator final : public Communicator {
 public:
  MpiCommunicator();  // MPI_COMM_WORLD, duplicated so strata's messages meet no one else's
  ~MpiCommunicator() override;  // waits for its pending sends
  int rank() const override { return rank_; }
  int size() const override { return size_; }
  void send(int to, std::vector<std::byte> message) override;
  std::vector<std::byte> receive(int from) override;
  std::vector<std::byte> spare_buffer() override;
  std::span<const std::byte> receive_into(int from, std::vector<std::byte>& buffer) override;
  void all_reduce_min(std::span<int> values) override;           // MPI_Allreduce
  std::vector<std::byte> broadcast(std::vector<std::byte> message) override;  // MPI_Bcast
  // Every rank waits here until all have arrived (for timing frames alike on all ranks).
  void barrier();

 private:
  struct Pending;
  void retire_finished_sends();

  struct Handle;
  std::unique_ptr<Handle> handle_;
  int rank_ = 0, size_ = 1;
  std::vector<std::unique_ptr<Pending>> pending_;
  // Buffers of finished sends, handed out again by spare_buffer: their pages are already mapped.
  std::vector<std::vector<std::byte>> spares_;
};

}  // namespace strata
