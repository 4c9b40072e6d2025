<PAMDataset>
  <PAMRasterBand band="1">
    <Metadata>
      <MDI key="STATISTICS_MAXIMUM">2816</MDI>
      <MDI key="STATISTICS_MEAN">1732.5246638315</MDI>
      <MDI key="STATISTICS_MINIMUM">383</MDI>
      <MDI key="STATISTICS_STDDEV">551.00171657367</MDI>
      <MDI key="STATISTICS_VALID_PERCENT">100</MDI>
    </Metadata>
  </PAMRasterBand>
</PAMDataset>
