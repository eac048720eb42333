// Engine results -> API messages (the other half of the worker's mapping).
#pragma once

#include "engine/adjust/adjustment_study.h"
#include "sorter/v1/results.pb.h"

namespace sorter::worker {

v1::AdjustmentResult ToAdjustmentResult(const engine::AdjustmentStudyResult& result);
engine::AdjustmentRow FromAdjustmentRow(const v1::AdjustmentRow& row);

}  // namespace sorter::worker
