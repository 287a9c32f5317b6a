#pragma once
// The transport between compositing ranks. The sort-last strategies (direct send, binary swap,
// radix-k, tree) and a Renderer across ranks are written against this interface only, so running
// them across processes means an adapter (strata::mpi's MpiCommunicator; sockets), not a rewrite.
// InProcessHub provides ranks on threads. A Communicator is used by one thread of its rank at a time;
// a transport reports its own failures (std::runtime_error from InProcessHub; MPI aborts the job).
#include <cstddef>
#include <span>
#include <vector>

namespace strata {

class Communicator {
 public:
  virtual ~Communicator();
  virtual int rank() const = 0;
  virtual int size() const = 0;
  // Messages from one rank to another arrive in the order they were sent. send may return before
  // the message is received; receive blocks until a message from `from` arrives.
  virtual void send(int to, std::vector<std::byte> message) = 0;
  virtual std::vector<std::byte> receive(int from) = 0;

  // Buffer reuse, for transports that can: a fresh multi-megabyte buffer pays a page fault per 4 KiB
  // on its first write (1-2 GB/s here), several times a frame. The defaults allocate, as above.
  // A buffer whose send has finished, to encode the next message into (empty when none is free).
  virtual std::vector<std::byte> spare_buffer() { return {}; }
  // Receives into `buffer`, grown but never shrunk so its pages stay mapped; returns the message.
  virtual std::span<const std::byte> receive_into(int from, std::vector<std::byte>& buffer) {
    buffer = receive(from);
    return buffer;
  }

  // Collectives, for ranks that agree on a status (apps/cluster_agreement.hpp) rather than exchange
  // pixels. Every rank calls them at the same point, with no point-to-point message outstanding. The
  // defaults go through rank 0 with send and receive (2(P - 1) messages); MpiCommunicator uses MPI's.
  // The element-wise minimum over every rank's `values`, in place (all ranks pass the same length).
  virtual void all_reduce_min(std::span<int> values);
  // Rank 0's `message` on every rank (what the others pass is ignored).
  virtual std::vector<std::byte> broadcast(std::vector<std::byte> message);
};

}  // namespace strata
