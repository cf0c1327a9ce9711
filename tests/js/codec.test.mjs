// Checks js/codec.js: the {dtype, shape, buffer} arrays between the kernel and the widgets.
// Run from tests/test_tug_js.py (node --test).
import { test } from "node:test";
import assert from "node:assert/strict";
import { decode, decodeData, encode, DTYPES } from "../../js/codec.js";

test("decode: every dtype, bit-exact float64, shape kept, buffers by index", () => {
  const f = new Float64Array([0.1, -0, 1e-300, Number.MAX_VALUE, NaN, 1 / 3]);
  const d = decode({ dtype: "float64", shape: [2, 3], buffer: new DataView(f.buffer) });
  assert.deepEqual(d.shape, [2, 3]);
  assert.equal(d.dtype, "float64");
  assert.ok(d.data instanceof Float64Array);
  assert.deepEqual(new Uint8Array(d.data.buffer, d.data.byteOffset, 48), new Uint8Array(f.buffer));
  const i = Int32Array.from([1, -2, 2 ** 31 - 1]);
  assert.deepEqual(Array.from(decodeData({ dtype: "int32", shape: [3], buffer: 1 }, [new ArrayBuffer(4), i.buffer])), [
    1,
    -2,
    2 ** 31 - 1,
  ]);
  for (const dtype of DTYPES) {
    const r = decode({ dtype, shape: [0], buffer: new ArrayBuffer(0) });
    assert.equal(r.data.length, 0, dtype);
  }
  assert.deepEqual(DTYPES.sort(), ["float32", "float64", "int16", "int32", "int8", "uint16", "uint32", "uint8"]);
  assert.equal(decode(null), null);
  assert.equal(decode(undefined), null);
  assert.equal(decodeData(null), null);
  // a scalar (shape []) is one element
  assert.deepEqual(Array.from(decodeData({ dtype: "uint8", shape: [], buffer: new Uint8Array([7]) })), [7]);
});

test("decode: a view at an odd offset is copied, an aligned one shares the bytes", () => {
  const bytes = new Uint8Array(17);
  const f = new Float64Array([1.5, -2.25]);
  bytes.set(new Uint8Array(f.buffer), 1);
  const odd = decodeData({ dtype: "float64", shape: [2], buffer: new DataView(bytes.buffer, 1, 16) });
  assert.deepEqual(Array.from(odd), [1.5, -2.25]);
  const aligned = new Uint8Array(24);
  aligned.set(new Uint8Array(f.buffer), 8);
  const view = decodeData({ dtype: "float64", shape: [2], buffer: new DataView(aligned.buffer, 8, 16) });
  assert.equal(view.buffer, aligned.buffer);
  assert.equal(view.byteOffset, 8);
  assert.deepEqual(Array.from(view), [1.5, -2.25]);
});

test("decode: wrong sizes, unknown dtypes and missing buffers are refused by name", () => {
  assert.throws(
    () => decode({ dtype: "float64", shape: [3], buffer: new ArrayBuffer(16) }),
    /float64 array of shape \[3\] needs 24 bytes, got 16/,
  );
  assert.throws(() => decode({ dtype: "float64", shape: [1], buffer: new ArrayBuffer(16) }), /needs 8 bytes, got 16/);
  assert.throws(
    () => decode({ dtype: "complex128", shape: [1], buffer: new ArrayBuffer(16) }),
    /unknown dtype "complex128"/,
  );
  assert.throws(
    () => decode({ dtype: "int8", shape: [1], buffer: 2 }, [new ArrayBuffer(1)]),
    /buffer index 2 is not among the 1 message buffers/,
  );
  assert.throws(
    () => decode({ dtype: "int8", shape: [1], buffer: 1 }, [new ArrayBuffer(1)]),
    /buffer index 1 is not among the 1 message buffers/,
  ); // one past the end
  assert.throws(() => decode({ dtype: "int8", shape: [1], buffer: -1 }, [new ArrayBuffer(1)]), /buffer index -1/);
  assert.throws(() => decode({ dtype: "int8", shape: [1], buffer: 0 }), /not among the 0 message buffers/);
  assert.throws(() => decode({ dtype: "int8", shape: [1], buffer: [1] }), /expected binary data, got \[object Array\]/);
});

test("encode: dtype from the array, shape default, a view becomes an array that owns its buffer", () => {
  const a = new Float32Array([1, 2, 3, 4]);
  const e = encode(a, [2, 2]);
  assert.equal(e.dtype, "float32");
  assert.deepEqual(e.shape, [2, 2]);
  assert.equal(e.buffer, a); // whole buffer: sent as is
  const whole = new Float64Array([1, 2, 3, 4, 5]);
  const sub = whole.subarray(1, 3);
  const es = encode(sub);
  assert.deepEqual(es.shape, [2]);
  assert.notEqual(es.buffer.buffer, whole.buffer);
  assert.equal(es.buffer.buffer.byteLength, 16);
  assert.deepEqual(Array.from(es.buffer), [2, 3]);
  const head = encode(whole.subarray(0, 2)); // offset 0 but not the whole buffer: still copied
  assert.equal(head.buffer.buffer.byteLength, 16);
  assert.deepEqual(Array.from(decodeData(encode(Int16Array.from([-3, 4])))), [-3, 4]);
  assert.throws(() => encode([1, 2]), /encode needs a typed array/);
  assert.throws(() => encode(new BigInt64Array(1)), /encode needs a typed array/);
});
