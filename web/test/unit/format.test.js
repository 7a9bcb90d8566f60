// The page's one number formatter: what every panel prints for a value, an
// angle, a missing value and a failure.
import assert from 'node:assert/strict';
import { test } from 'node:test';
import { MISSING, deg, describeError, fmt } from '../../src/ui/format.js';

test('a number gets its fixed decimals and a real minus sign', () => {
  assert.equal(fmt(3.14159), '3.14');
  assert.equal(fmt(-0.5, 1), '\u22120.5');
  assert.equal(fmt(-12.345, 0), '\u221212');
  assert.equal(fmt(0, 3), '0.000');
});

test('null, undefined and what is not a finite number print as the missing mark', () => {
  for (const v of [null, undefined, NaN, Infinity, -Infinity, '3']) assert.equal(fmt(v), MISSING);
  assert.equal(MISSING, '\u2013');
});

test('an angle gets its degree sign, or is missing', () => {
  assert.equal(deg(35), '35°');
  assert.equal(deg(NaN), MISSING);
  assert.equal(deg(undefined), MISSING);
});

test('a failure says what failed, the problem\'s detail, its field and the HTTP status', () => {
  assert.equal(
    describeError('The run could not be started', { detail: 'alpha out of range', field: 'matrix.alpha_deg', status: 422 }),
    'The run could not be started: alpha out of range [field matrix.alpha_deg] (HTTP 422)',
  );
  assert.equal(describeError('Reading failed', new Error('offline')), 'Reading failed: offline');
});
