#pragma once
// expectRefused: the deck must end in an InputError before its first step, and the message
// must hold every one of `words` (typically the deck location, the cause and the remedy).
// The message is printed, so a test log shows what a user would read.
#include <gtest/gtest.h>

#include <cstdio>
#include <initializer_list>
#include <string>

#include "core/errors.hpp"
#include "support/deck_runner.hpp"

namespace meltdem::testsupport {

inline void expectRefused(const std::string& deck, std::initializer_list<const char*> words) {
  bool stepped = false;
  try {
    runDeck(deck, [&](const Simulation&) { stepped = true; });
    ADD_FAILURE() << "the deck was not refused";
  } catch (const InputError& e) {
    const std::string m = e.what();
    std::printf("refused: %s\n", m.c_str());
    for (const char* w : words) EXPECT_NE(m.find(w), std::string::npos) << "no '" << w << "' in: " << m;
  }
  EXPECT_FALSE(stepped) << "a step ran before the refusal";
}

}  // namespace meltdem::testsupport
