# expect: the case file is empty
# geometry: {kind: bulk_strip}
