#pragma once
// The transport between compositing ranks. Sort-last algorithms (direct send now; binary swap or
// radix-k later) are written against this interface only, so running them across processes means
// adding an adapter (MPI, sockets), not rewriting them. InProcessHub provides ranks on threads.
#include <cstddef>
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
};

}  // namespace strata
