// js/kit.js: listeners, sends and disposal of a widget view, with a stand-in model, under node.
import { test } from "node:test";
import assert from "node:assert/strict";
import { widgetKit } from "../../js/kit.js";

class FakeModel {
  constructor(state = {}) {
    this.state = state;
    this.handlers = new Map();
    this.sent = [];
  }
  get(name) {
    return this.state[name];
  }
  on(events, fn) {
    for (const e of events.split(" ")) (this.handlers.get(e) || this.handlers.set(e, new Set()).get(e)).add(fn);
  }
  off(events, fn) {
    for (const e of events.split(" ")) this.handlers.get(e)?.delete(fn);
  }
  send(msg) {
    this.sent.push(msg);
  }
  set(name, value) {
    this.state[name] = value;
    for (const fn of this.handlers.get(`change:${name}`) || []) fn();
  }
  count() {
    let n = 0;
    for (const s of this.handlers.values()) n += s.size;
    return n;
  }
}

function fakeRoot() {
  return {
    dataset: {},
    removed: false,
    sfw: {},
    remove() {
      this.removed = true;
    },
  };
}

test("without seq, send passes the message through unchanged", () => {
  const model = new FakeModel();
  const kit = widgetKit(model, fakeRoot());
  kit.send({ type: "build" });
  assert.deepEqual(model.sent, [{ type: "build" }]);
  assert.equal(model.count(), 0);
});

test("with seq, messages are numbered past the view's own and Python's last seq", () => {
  const model = new FakeModel({ seq: 0 });
  const root = fakeRoot();
  const kit = widgetKit(model, root, { seq: true });
  assert.deepEqual(root.dataset, { sentSeq: "0", echoSeq: "0" });
  kit.send({ type: "flip", uid: 3 });
  kit.send({ type: "flip", uid: 4 });
  assert.deepEqual(
    model.sent.map((m) => m.seq),
    [1, 2],
  );
  assert.equal(model.sent[0].uid, 3);
  assert.deepEqual(root.dataset, { sentSeq: "2", echoSeq: "0" });
  model.set("seq", 2); // Python caught up: the marker follows
  assert.equal(root.dataset.echoSeq, "2");
  model.set("seq", 7); // another view of the same model sent 5 more
  kit.send({ type: "match" });
  assert.equal(model.sent[2].seq, 8);
  assert.equal(kit.sentSeq, 8);
});

test("dispose removes every DOM and model listener, then the root and its test handle", () => {
  const model = new FakeModel({ seq: 0 });
  const root = fakeRoot();
  const target = new EventTarget();
  const kit = widgetKit(model, root, { seq: true });
  let clicks = 0,
    changes = 0;
  kit.on(target, "click", () => {
    clicks += 1;
  });
  kit.watch("change:cards change:summary", () => {
    changes += 1;
  });
  target.dispatchEvent(new Event("click"));
  model.set("cards", []);
  model.set("summary", {});
  assert.equal(clicks, 1);
  assert.equal(changes, 2);
  kit.dispose();
  target.dispatchEvent(new Event("click"));
  model.set("cards", [1]);
  assert.equal(clicks, 1);
  assert.equal(changes, 2);
  assert.equal(model.count(), 0); // change:seq too
  assert.ok(root.removed);
  assert.equal(root.sfw, undefined);
});
