# expect: expected a mapping of sections .*\(got str\)
just a sentence, not a case
