// SPDX-License-Identifier: MIT
// Names of the interface-board variants.
#include "petmoco/model/interface_board.hpp"

namespace petmoco::model {

const char* interfaceBoardName(InterfaceBoard board) noexcept {
  return board == InterfaceBoard::kQla ? "qla" : "8ch";
}

bool parseInterfaceBoard(const std::string& text, InterfaceBoard& out) noexcept {
  if (text == "8ch") {
    out = InterfaceBoard::kEightChannel;
    return true;
  }
  if (text == "qla") {
    out = InterfaceBoard::kQla;
    return true;
  }
  return false;
}

}  // namespace petmoco::model
