// The carousel's progress text shows balanced accuracy beside agreement (issue #15).
import { test } from "node:test";
import assert from "node:assert/strict";
import { progressText } from "../../js/carousel.js";

test("balanced accuracy is shown beside agreement once measured", () => {
  const text = progressText({ answered: 40, built: true, agreement: 0.94, balanced_accuracy: 0.73 });
  assert.match(text, /agreement 94%/);
  assert.match(text, /balanced accuracy 73%/);
});

test("no balanced accuracy before it is measured", () => {
  const text = progressText({ answered: 40, built: true });
  assert.doesNotMatch(text, /balanced/);
});
