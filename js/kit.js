// The widget kit: what every sfwidgets front end does the same way. Listeners on the page and
// on the model are added through it and all removed by one dispose(); messages to Python go
// through send(), which with `seq` numbers them and keeps the root's data-sent-seq /
// data-echo-seq markers (Python echoes the last number it handled in its `seq` trait).

/**
 * A kit for one rendered view: `model` is the anywidget model, `root` the view's root element.
 * Options: `seq` (true: number the messages and follow the model's `seq` trait).
 * Returns {on, watch, send, syncSeq, sentSeq, dispose}.
 */
export function widgetKit(model, root, { seq = false } = {}) {
  const undo = [];
  let sent = 0;

  /** `fn` for DOM events `type` on `target` until dispose. */
  function on(target, type, fn, options) {
    target.addEventListener(type, fn, options);
    undo.push(() => target.removeEventListener(type, fn, options));
  }

  /** `fn` for the model's `events` (e.g. "change:cards" or "change:a change:b") until dispose. */
  function watch(events, fn) {
    model.on(events, fn);
    undo.push(() => model.off(events, fn));
  }

  function syncSeq() {
    root.dataset.sentSeq = String(sent);
    root.dataset.echoSeq = String(model.get("seq") || 0);
  }

  /** A custom message to Python; with `seq`, numbered past both this view's last one and the
   * last one Python has seen (another view of the same model may have sent in between). */
  function send(msg) {
    if (!seq) {
      model.send(msg);
      return;
    }
    sent = Math.max(sent, model.get("seq") || 0) + 1;
    model.send({ ...msg, seq: sent });
    syncSeq();
  }

  /** Remove every listener (the last added first), then the root and its test handle. */
  function dispose() {
    while (undo.length) undo.pop()();
    delete root.sfw;
    root.remove();
  }

  if (seq) {
    watch("change:seq", syncSeq);
    syncSeq();
  }
  return {
    on,
    watch,
    send,
    syncSeq,
    dispose,
    get sentSeq() {
      return sent;
    },
  };
}
