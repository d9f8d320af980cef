#pragma once
// A test suite base that loads the committed generic head and a subject generator once per suite.

#include <gtest/gtest.h>

#include "core/generic_head.h"
#include "synth/random_subject.h"

namespace headclone::testing {

class GenericHeadSuite : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    head_ = new GenericHead;
    ASSERT_TRUE(LoadGenericHead(DefaultGenericModelsFolder(), head_).ok());
    generator_ = new SubjectGenerator;
    ASSERT_TRUE(SubjectGenerator::Create(*head_, generator_).ok());
  }
  static void TearDownTestSuite() {
    delete generator_;
    delete head_;
    generator_ = nullptr;
    head_ = nullptr;
  }
  static inline GenericHead* head_ = nullptr;
  static inline SubjectGenerator* generator_ = nullptr;
};

}  // namespace headclone::testing
