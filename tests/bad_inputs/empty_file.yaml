# expect: the case file is empty
