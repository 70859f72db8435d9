// pipeline::mergePreparedTrials: what the window does after an event edit (re-prepare the
// edited trials, swap them into the session data), as a pipeline function of its own.
#include "pipeline_support.h"

#include <gtest/gtest.h>

using namespace kinframe;
using namespace kinframe::test;

TEST(MergePrepared, AReplacedTrialKeepsItsPlaceAFailedOneIsListedAndComesBack) {
    const std::string dir = makeSession("merge", "mini", false);
    auto session = io::loadSession(dir);
    ASSERT_TRUE(session.ok());
    const io::Edits edits;
    auto whole = pipeline::prepareSession(*session, edits, pipeline::makeProcessingOptions(edits));
    ASSERT_TRUE(whole.ok());
    ASSERT_GE(whole->trials.size(), 3u);
    const pipeline::PreparedTrial& target = whole->trials[1];
    const std::string key = target.key;

    // The trial's MB events moved: prepare it alone with the edit, then merge.
    io::Edits moved = edits;
    io::TrialEvents ev;
    ev.mb = EventPair{target.mbEvents.startS + 0.2, target.mbEvents.endS - 0.1};
    ev.kinect1 = target.kinectEvents.at(0);
    if (target.kinectEvents.size() > 1) {
        ev.kinect2 = target.kinectEvents[1]; // every stream's events, or they are proposed
    }
    moved.events[key] = ev;
    const std::vector<std::string> keys{key};
    const io::Session part = session->selectTrials([&](const std::string& k) { return k == key; });
    auto prepared = pipeline::prepareSession(part, moved, whole->options, true);
    ASSERT_TRUE(prepared.ok());
    ASSERT_EQ(prepared->trials.size(), 1u);
    const pipeline::SessionData merged =
        pipeline::mergePreparedTrials(*whole, keys, &*prepared, {});
    ASSERT_EQ(merged.trials.size(), whole->trials.size());
    EXPECT_EQ(merged.trials[1].key, key) << "in its place";
    EXPECT_NEAR(merged.trials[1].mbEvents.startS, target.mbEvents.startS + 0.2, 1e-9);
    EXPECT_EQ(merged.trials[1].subjectIndex, target.subjectIndex);
    for (size_t i : {size_t{0}, size_t{2}}) {
        EXPECT_EQ(merged.trials[i].key, whole->trials[i].key);
        EXPECT_EQ(merged.trials[i].mbFrames.size(), whole->trials[i].mbFrames.size());
        EXPECT_EQ(merged.trials[i].mbEvents.startS, whole->trials[i].mbEvents.startS);
    }
    EXPECT_EQ(merged.signature, pipeline::signPreparedData(merged));
    EXPECT_EQ(whole->trials[1].mbEvents.startS, target.mbEvents.startS) << "d left as it is";

    // The whole re-preparation failed: the trial is out and its failure listed.
    const pipeline::SessionData failed = pipeline::mergePreparedTrials(
        *whole, keys, nullptr, {{key, makeError("the file vanished")}});
    EXPECT_EQ(failed.trials.size(), whole->trials.size() - 1);
    for (const auto& t : failed.trials) {
        EXPECT_NE(t.key, key);
    }
    ASSERT_EQ(failed.failures.size(), 1u);
    EXPECT_EQ(failed.failures[0].key, key);
    // Prepared again later: back with its subject, the old failure dropped.
    auto again = pipeline::prepareSession(part, edits, whole->options, true);
    ASSERT_TRUE(again.ok());
    const pipeline::SessionData back = pipeline::mergePreparedTrials(failed, keys, &*again, {});
    EXPECT_EQ(back.trials.size(), whole->trials.size());
    EXPECT_TRUE(back.failures.empty());
    const auto it = std::find_if(back.trials.begin(), back.trials.end(),
                                 [&](const pipeline::PreparedTrial& t) { return t.key == key; });
    ASSERT_NE(it, back.trials.end());
    EXPECT_EQ(it->subjectIndex, target.subjectIndex);
}
